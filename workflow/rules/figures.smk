# Figures 3-15, Table 3 and the errata page ("items"). For each item the script
# workflow/scripts/figure.py computes its tidy data (railride.replication.figures), writes it as CSV
# (results/data/, results/tables/) and draws it (railride.replication.plots, style workflow/matplotlibrc)
# into results/figures/NAME.png and .pdf.
#
# Two ways to build the same files, with the same script (byte-identical results):
#   * one rule per item, named after it: `snakemake --cores 2 fig13` builds fig13 and what it
#     needs (the ride sweeps), nothing else;
#   * two batch rules, which the default target uses: each draws several items in one
#     process, so the interpreter start and the imports (~1 s a process) are paid twice
#     instead of 15 times. `ruleorder` makes a file target (all, the report) resolve to the
#     batches; a rule name (figNN, table3, errata) runs that rule.
# Both call workflow/scripts/figure.py with a list of items.
# Figs. 12-15 select from one shared ride sweep (results/intermediate/ride_sweeps.csv).


rule ride_sweeps:
    input:
        **VEHICLE_INPUTS,
    output:
        ride_sweeps_data=SWEEPS,
    log:
        "results/logs/ride_sweeps.log",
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


# = `ruleorder: batch_1 > batch_2 > fig03 > ... > errata`, from the lists above
workflow.ruleorder(*BATCHES, *ITEMS)


for _batch, _names in BATCHES.items():

    rule:
        name:
            _batch
        input:
            **items_inputs(_names),
        output:
            **items_outputs(_names, for_report=True),
        log:
            f"results/logs/{_batch}.log",
        conda:
            CONDA_ENV
        params:
            **items_params(_names),
        script:
            "../scripts/figure.py"


for _name in ITEMS:

    rule:
        name:
            _name
        input:
            **items_inputs([_name]),
        output:
            **items_outputs([_name]),
        log:
            f"results/logs/{_name}.log",
        conda:
            CONDA_ENV
        params:
            **items_params([_name]),
        script:
            "../scripts/figure.py"
