"""Figures and tables: for each name in the ``figures`` param, compute its tidy data
(railride.replication.figures), write every data output (``{name}_data``, ``{name}_modes``, ...) and, for a
figure, draw it (railride.replication.plots, style = the ``style`` input) and save PNG and PDF from the
same Figure. Each item's rule (workflow/rules/figures.smk) names one item; the ride sweeps of
Figs. 12-15 are the item ``ride_sweeps``.

Every file is written atomically; see ``_compute.compute`` and ``_draw.draw`` for the params.
"""

from _common import start_log, write_csv, write_text  # noqa: I001  (sets BLAS threads first)

from _compute import compute

sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)
for name in sm.params.figures:
    frames = compute(sm, name)
    for kind, value in frames.items():
        target = getattr(sm.output, f"{name}_{kind}")
        (write_text if isinstance(value, str) else write_csv)(value, target)
        log.info("%s: wrote %s", name, target)
    if hasattr(sm.output, f"{name}_png"):
        from _draw import draw  # matplotlib only where something is drawn

        draw(sm, name, frames)
