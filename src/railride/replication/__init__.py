"""The replication of the paper: its claims, declared readings, figures and report.

The engine (:mod:`railride` without this subpackage) models any vehicle, track and floor
point; this subpackage holds what is specific to the replicated study of the Shinkansen
series-100 car (Figs. 3-15, Table 3, the statements of ``data/targets/claims.csv``):

* :mod:`~railride.replication.context`, :mod:`~railride.replication.measures`,
  :mod:`~railride.replication.claims`: what a claim asks of the model, our value of each
  claimed quantity, and the judgement against the paper's value;
* :mod:`~railride.replication.readings`, :mod:`~railride.replication.bank`,
  :mod:`~railride.replication.scan`, :mod:`~railride.replication.scan_report`: the paper's
  open choices as declared readings, scanned jointly;
* :mod:`~railride.replication.figures`, :mod:`~railride.replication.plots` (Figs. 3-11),
  :mod:`~railride.replication.plots_speed` (Figs. 12-15, the scan): the data behind
  every figure and table of the paper, and their plots;
* :mod:`~railride.replication.report`: the validation table and the report's verdict table.

The import direction is one way: this subpackage uses the engine, the engine never imports
it (``tests/replication/test_layering.py``).
"""
