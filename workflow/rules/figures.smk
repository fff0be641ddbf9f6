# Figures 3-15, Table 3 and the errata page ("items"). For each item the script
# workflow/scripts/figure.py computes its tidy data (railride.replication.figures), writes it as CSV
# (results/data/, results/tables/) and draws it (railride.replication.plots, style workflow/matplotlibrc)
# into results/figures/NAME.png and .pdf.
#
# One rule per item, all made from the one definition below and named after the item, so that
# a rule name means one figure everywhere: `snakemake --cores 2 fig09` builds Fig. 9 and what
# it needs, `snakemake --cores 2 --forcerun fig09` redraws it within the default target. (Not a
# wildcard rule: the items write different sets of files, e.g. the modes marked on the PSD
# figures or Table 3's HTML; and not batches: a file made by two rules needs a ruleorder,
# which made --forcerun figNN resolve to the batch and do nothing.)
# Figs. 12-15 select from one shared ride sweep (results/intermediate/ride_sweeps.csv).


rule ride_sweeps:
    """The ride index of every point, body variant and coherence model against speed, once for
    Figs. 12-15 (railride.replication.figures.ride_sweeps)."""
    input:
        **VEHICLE_INPUTS,
    output:
        ride_sweeps_data=SWEEPS,
    log:
        "results/logs/ride_sweeps.log",
    benchmark:
        "results/benchmarks/ride_sweeps.tsv"
    conda:
        CONDA_ENV
    params:
        figures=["ride_sweeps"],
        opts={"ride_sweeps": FIGURES_RIDE},
        spectrum=config["spectrum"],
        grid=config["grid"],
        ride_index=FIGURES_RIDE_INDEX,
        reading=FIGURES_AT,
    script:
        "../scripts/figure.py"


for _name in ITEMS:

    rule:
        f"""{ITEM_DOCS[_name]}"""
        name:
            _name
        input:
            **items_inputs([_name]),
        output:
            **items_outputs([_name], for_report=True),
        log:
            f"results/logs/{_name}.log",
        benchmark:
            f"results/benchmarks/{_name}.tsv"
        conda:
            CONDA_ENV
        params:
            **items_params([_name]),
        script:
            "../scripts/figure.py"
