# Figures 3-16, Table 3, the errata page and the ride sweeps ("items", items.smk). For each
# item the script workflow/scripts/figure.py computes its tidy data (railride.replication.figures,
# railride.simcheck), writes it as CSV (results/data/, results/tables/) and draws it
# (railride.replication.plots, style workflow/matplotlibrc) into results/figures/NAME.png, .pdf.
#
# One rule per item, named after it, so that a rule name means one figure everywhere:
# `snakemake --cores 2 fig09` builds Fig. 9 and what it needs, `snakemake --cores 2 --forcerun
# fig09` redraws it within the default target. (Not a wildcard rule: the items write different
# sets of files, e.g. the modes marked on the PSD figures or Table 3's HTML.) The default target
# runs the items in batches instead (BATCHES, items.smk: one process imports the libraries once
# for several items), which make the same files and are preferred by the ruleorder below.
# A ruleorder alone made --forcerun fig09 pick the batch and do nothing; so a batch has one more
# input (batch_gate) when the command line names an item's rule or file: a file that no rule
# makes, which rules the batch out and leaves every item to its own rule. (The command line's
# settings are not known while the Snakefile is parsed, only when the DAG is built, when input
# functions run; a missing input is how Snakemake chooses between rules making the same file.)
# A batch and its items' rules share inputs and params (the batch's), so that the files one
# wrote are up to date for the other; for the same reason only the batches have a benchmark:
# file (Snakemake dates a job's outputs by its benchmark file too, and an item's file from an
# older run would make the item out of date after every batch run).
# Figs. 12-15 select from one ride sweep, computed once in the job that draws them and written
# to results/intermediate/ride_sweeps.csv by the item ride_sweeps.


for _name in ITEMS:

    rule:
        f"""{ITEM_DOCS[_name]}"""
        name:
            _name
        input:
            **items_inputs(BATCHES[BATCH_OF[_name]]),
        output:
            **items_outputs([_name], for_report=True),
        log:
            f"results/logs/{_name}.log",
        conda:
            CONDA_ENV
        params:
            **items_params(BATCHES[BATCH_OF[_name]]),
        script:
            "../scripts/figure.py"


for _batch, _names in BATCHES.items():

    rule:
        f"""{", ".join(_names)} in one process (the default target; the same files as their rules)."""
        name:
            _batch
        input:
            **items_inputs(_names),
            gate=batch_gate,
        output:
            **items_outputs(_names, for_report=True),
        log:
            f"results/logs/{_batch}.log",
        benchmark:
            f"results/benchmarks/{_batch}.tsv"
        conda:
            CONDA_ENV
        params:
            **items_params(_names),
        script:
            "../scripts/figure.py"

    workflow.ruleorder(_batch, *_names)
