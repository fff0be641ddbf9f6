# Figures 3-16, Table 3, the errata page and the ride sweeps of Figs. 12-15 ("items"): what
# each writes, reads and is shaped by, and how the report shows it. The rules are in
# figures.smk.

PSD_FIGURES = ["fig03", "fig04", "fig05", "fig07", "fig08", "fig10", "fig11"]
SWEEP_FIGURES = ["fig12", "fig13", "fig14", "fig15"]
ERRATA = "docs/errata.md"
# the errata page only where docs/ is part of the tree (a copy of the workflow may leave it out)
# Fig. 16 (not in the paper): the time-domain simulator (railride.simulate, railride.simcheck)
# against the frequency-domain chain.
ITEMS = (
    FIGURES
    + ["fig16", "table3"]
    + (["errata"] if Path(ERRATA).exists() else [])
    + ["ride_sweeps"]
)
# What each item's rule makes (its docstring, `snakemake --list-rules`).
ITEM_DOCS = {
    **{
        f: f"Fig. {int(f[3:])}: its plotted data and marks (CSV), PNG and PDF."
        for f in FIGURES
    },
    "fig16": "Fig. 16: time-domain records against the frequency-domain chain (PSD and "
    "ride index): data (CSV), PNG and PDF.",
    "ride_sweeps": "The ride index of every point, body variant and coherence model against "
    "speed (the data Figs. 12-15 select from; railride.replication.figures.ride_sweeps).",
    "table3": "Table 3, the averaging frequencies: CSV, Markdown and HTML.",
    "errata": "The errata page: docs/errata.md as HTML.",
}
SWEEPS = "results/intermediate/ride_sweeps.csv"

# Report layout: category Figures, one subcategory per section of the paper.
SECTIONS = {
    "Sec. 4.1: running test and averaging": ["fig03", "fig04", "fig05"],
    "Sec. 4.2: bending, torsion and rail coherence": [
        "fig06",
        "fig07",
        "fig08",
        "fig09",
        "fig10",
        "fig11",
    ],
    "Sec. 4.3: ride index against speed": SWEEP_FIGURES,
    "Beyond the paper: time domain": ["fig16"],
}
SECTION_OF = {fig: sec for sec, figs in SECTIONS.items() for fig in figs}
FILE_LABELS = {
    "png": "figure (PNG)",
    "pdf": "figure (PDF)",
    "data": "plotted data (CSV)",
    "modes": "car-body modes marked (CSV)",
    "paper": "the paper's statements marked (CSV)",
    "averaging": "averaging frequencies marked (CSV)",
    "html": "table (HTML)",
    "psd": "PSD panel's data (CSV)",
}


def item_outputs(name):
    """kind -> path of every file an item writes."""
    if name == "table3":
        return dict(
            data="results/tables/table3.csv",
            markdown="results/tables/table3.md",
            html="results/tables/table3.html",
        )
    if name == "errata":
        return dict(html="results/report/errata.html")
    if name == "ride_sweeps":
        return dict(data=SWEEPS)
    out = dict(psd="results/data/fig16_psd.csv") if name == "fig16" else {}
    out["data"] = f"results/data/{name}.csv"
    if name in PSD_FIGURES:
        out["modes"] = f"results/data/{name}_modes.csv"
    if name == "fig05":
        out["averaging"] = "results/data/fig05_averaging.csv"
    opts = config.get(name, {})
    if "claims" in opts or "paper_values" in opts:
        out["paper"] = f"results/data/{name}_paper.csv"
    out["png"] = f"results/figures/{name}.png"
    out["pdf"] = f"results/figures/{name}.pdf"
    return out


def reported(name, kind, path):
    """``path`` flagged for the HTML report (category, subcategory, caption, labels)."""
    if name == "ride_sweeps":
        return path
    if name == "errata":
        return report(path, caption="../report/errata.rst", category="Errata")
    if name == "table3":
        if kind == "markdown":  # the HTML shows it inline; the Markdown stays a file
            return path
        return report(
            path,
            caption="../report/table3.rst",
            category="Tables",
            subcategory="Table 3: averaging frequencies",
            labels={"table": "Table 3", "file": FILE_LABELS.get(kind, kind)},
        )
    return report(
        path,
        caption=f"../report/{name}.rst",
        category="Figures",
        subcategory=SECTION_OF[name],
        labels={"figure": f"Fig. {int(name[3:])}", "file": FILE_LABELS.get(kind, kind)},
    )


def items_outputs(names, for_report=False):
    return {
        f"{name}_{kind}": (reported(name, kind, path) if for_report else path)
        for name in names
        for kind, path in item_outputs(name).items()
    }


def items_inputs(names):
    inputs = dict(lib=LIB_COMPUTE, style=STYLE, plot_lib=LIB_PLOT)
    if any(n != "errata" for n in names):
        inputs.update(VEHICLE_INPUTS)
    if "fig16" in names:
        inputs["simulate_lib"] = SIMULATE_LIB
    if any(
        "claims" in config.get(n, {}) or "paper_values" in config.get(n, {})
        for n in names
    ):
        inputs["claims"] = CLAIMS
    if "errata" in names:
        inputs["errata"] = ERRATA
    if "errata" in names or "table3" in names:
        inputs["report_lib"] = LIB_REPORT
    return inputs


def items_params(names):
    """The slice of the config that shapes these items (a change reruns their batch)."""
    p = dict(
        figures=list(names),
        opts={n: config.get(n, {}) for n in names},
        reading=FIGURES_AT,
    )
    if any(n in PSD_FIGURES + SWEEP_FIGURES + ["fig16"] for n in names):
        p["coherence"] = config["coherence"]
    if any(
        n in PSD_FIGURES + SWEEP_FIGURES + ["fig09", "fig16", "ride_sweeps"]
        for n in names
    ):
        p["spectrum"] = config["spectrum"]
    if any(n in PSD_FIGURES for n in names):
        p.update(grid=config["grid"], psd=config["psd"])
    if any(n in SWEEP_FIGURES + ["ride_sweeps"] for n in names):
        # the sweep figures compute the ride sweeps in their own process (once per job)
        p["opts"]["ride_sweeps"] = FIGURES_RIDE
        p.update(grid=config["grid"], ride_index=FIGURES_RIDE_INDEX)
    if any(n in SWEEP_FIGURES for n in names):
        p["marks_kmh"] = config["ride"]["marks_kmh"]
    return p


# The default target makes the items in one batch job, one process, so that the interpreter,
# numpy, pandas, matplotlib and the library are imported once instead of once per item (the
# imports were 18 of the 32 CPU-s of the per-item jobs). One batch, not two: the verdict chain
# is one job of about the same CPU (rule validation), so the two jobs fill the two cores of
# `--cores 2` together, and a second figure batch would import everything once more
# (benchmarks/README.md, "The pipeline under 10 s").
BATCHES = {"figures": ITEMS}
BATCH_OF = {name: batch for batch, names in BATCHES.items() for name in names}


def items_named():
    """The items whose rule or file the command line names (a target, --forcerun, --until,
    --omit-from); empty while the Snakefile is parsed (the settings come later)."""
    s = workflow.dag_settings
    if s is None:
        return []
    words = {
        os.path.normpath(str(w))
        for w in (*s.targets, *s.forcerun, *s.until, *s.omit_from)
    }
    return [
        n
        for n in ITEMS
        if n in words
        or any(os.path.normpath(p) in words for p in item_outputs(n).values())
    ]


def batch_gate(wildcards):
    """Nothing for the default run. When the command line names an item, a file that no rule
    makes: the batch cannot run, so every item is made by its own rule (the rule named is the
    one that runs, `--forcerun fig09` redraws Fig. 9)."""
    named = items_named()
    return [f"results/.per-item rules asked for: {' '.join(named)}"] if named else []


ALL_TARGETS += [
    p for name in ITEMS for p in item_outputs(name).values() if p not in ALL_TARGETS
]
