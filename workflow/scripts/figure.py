"""Figures and tables: for each name in the ``figures`` param that has outputs in this job
(a batch makes all of them, an item's rule one), compute its tidy data
(railride.replication.figures), write every data output (``{name}_data``, ``{name}_modes``, ...) and, for a
figure, draw it (railride.replication.plots, style = the ``style`` input) and save PNG and PDF from the
same Figure. Each item's rule (workflow/rules/figures.smk) names one item; the ride sweeps of
Figs. 12-15 are the item ``ride_sweeps``.

Every file is written atomically; see ``_compute.compute`` and ``_draw.draw`` for the params.
"""

import gc

# No cyclic garbage collection in this job: it makes a fixed, small set of files, and the
# collections (~500, walking the libraries' objects again and again) took 0.35 and 0.30 s of
# CPU in the two batch jobs; their cyclic garbage (the figures' artists, ~30 MB in all) is left
# to the end of the process (peak memory ~230 -> ~260 MB and ~280 -> ~310 MB).
gc.disable()

from _common import start_log, write_csv, write_text  # noqa: I001  (sets BLAS threads first)

from _compute import compute

KEYS = ("data", "html")
sm = snakemake  # noqa: F821  (injected by Snakemake)
log = start_log(sm)
# The items this job makes: those of the ``figures`` param (its batch) with outputs here
# (every item writes its data, or for the errata page its HTML).
names = [n for n in sm.params.figures if any(hasattr(sm.output, f"{n}_{k}") for k in KEYS)]
for name in names:
    frames = compute(sm, name)
    for kind, value in frames.items():
        target = getattr(sm.output, f"{name}_{kind}")
        (write_text if isinstance(value, str) else write_csv)(value, target)
        log.info("%s: wrote %s", name, target)
    if hasattr(sm.output, f"{name}_png"):
        from _draw import draw  # matplotlib only where something is drawn

        draw(sm, name, frames)
