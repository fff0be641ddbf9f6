# Design studies beyond the paper (README "Design studies"). Separate targets, never part of
# `rule all`, and every output lies under results/studies/ (the replication's files are not
# touched):
#
#   study_<name>   one job per scenario of config/studies/<name>.yaml, then a summary
#   floor_map      ride index over the floor, worst point, heat map
#   charts         design charts over first-bending frequency / damping x speed
#   sensitivity    Sobol indices: design -> shard jobs -> indices (scale-out: workflow/profiles/)
#   studies        all of the above
#
# Each rule declares threads and resources (mem_mb, runtime in minutes) so that the same
# workflow runs with `--cores 2` or through an executor plugin (`--profile workflow/profiles/slurm`).

STUDY_LIB = LIB_COMPUTE + [
    f"src/railride/{m}.py" for m in ("studies", "floormap", "charts", "sensitivity")
]
STUDY_FIGURE = ["png", "pdf"]


wildcard_constraints:
    study="|".join(STUDY_NAMES) or "no-study",
    scenario="[A-Za-z0-9][A-Za-z0-9_.-]*",
    shard="[0-9]+",


rule study_scenario:
    """One scenario of a design study sheet: its ride-index sweep."""
    input:
        sheet="config/studies/{study}.yaml",
        files=lambda wc: sorted(set(study(wc.study).scenario(wc.scenario).files)),
        lib=STUDY_LIB,
    output:
        sweep="results/studies/{study}/{scenario}/sweep.csv",
    log:
        "results/logs/studies/{study}/{scenario}.log",
    benchmark:
        "results/benchmarks/studies/{study}/{scenario}.tsv"
    conda:
        CONDA_ENV
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/study.py"


rule study_summary:
    """A design study's summary: every scenario side by side, the worst by speed, a figure."""
    input:
        sheet="config/studies/{study}.yaml",
        sweeps=lambda wc: expand(
            "results/studies/{study}/{scenario}/sweep.csv",
            study=wc.study,
            scenario=study(wc.study).names,
        ),
        style=STYLE,
        plot_lib=LIB_PLOT,
    output:
        summary="results/studies/{study}/summary.csv",
        worst="results/studies/{study}/worst_by_speed.csv",
        png="results/studies/{study}/summary.png",
        pdf="results/studies/{study}/summary.pdf",
    log:
        "results/logs/studies/{study}/summary.log",
    conda:
        CONDA_ENV
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/study.py"


for _name in STUDY_NAMES:

    rule:
        f"""The design study {_name} (target: config/studies/{_name}.yaml)."""
        name:
            f"study_{_name}"
        input:
            rules.study_summary.output.summary.format(study=_name),
            rules.study_summary.output.png.format(study=_name),


rule floor_map:
    """The ride index over the whole floor, its worst point and a heat map."""
    input:
        **VEHICLE_INPUTS,
        study_lib=STUDY_LIB,
        style=STYLE,
        plot_lib=LIB_PLOT,
    output:
        map="results/studies/floor_map/floor_map.csv",
        worst="results/studies/floor_map/worst_point.csv",
        points="results/studies/floor_map/points.csv",
        png="results/studies/floor_map/floor_map.png",
        pdf="results/studies/floor_map/floor_map.pdf",
    log:
        "results/logs/studies/floor_map.log",
    benchmark:
        "results/benchmarks/studies/floor_map.tsv"
    conda:
        CONDA_ENV
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        opts=STUDIES_CFG.get("floor_map"),
        spectrum=config["spectrum"],
        grid=config["grid"],
        ride_index=config["ride_index"],
    script:
        "../scripts/floor_map.py"


rule charts:
    """Design charts: ride index and flexible/rigid ratio over the first bending frequency or damping x speed."""
    input:
        **VEHICLE_INPUTS,
        study_lib=STUDY_LIB,
        style=STYLE,
        plot_lib=LIB_PLOT,
    output:
        frequency="results/studies/charts/chart_frequency.csv",
        damping="results/studies/charts/chart_damping.csv",
        minimum="results/studies/charts/minimum_frequency.csv",
        frequency_png="results/studies/charts/chart_frequency.png",
        frequency_pdf="results/studies/charts/chart_frequency.pdf",
        damping_png="results/studies/charts/chart_damping.png",
        damping_pdf="results/studies/charts/chart_damping.pdf",
    log:
        "results/logs/studies/charts.log",
    benchmark:
        "results/benchmarks/studies/charts.tsv"
    conda:
        CONDA_ENV
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        opts=STUDIES_CFG.get("charts"),
        spectrum=config["spectrum"],
        grid=config["grid"],
        ride_index=config["ride_index"],
    script:
        "../scripts/charts.py"


if SENSITIVITY_SHEET:

    # the design and the aggregate are quick: run them on the submitting machine; only the
    # shards go to the executor
    localrules:
        sensitivity_design,
        sensitivity_indices,

    rule sensitivity_design:
        """The sample design of the Sobol sensitivity study."""
        input:
            sheet=SENSITIVITY_SHEET,
            lib=STUDY_LIB,
        output:
            design="results/studies/sensitivity/design.csv",
        log:
            "results/logs/studies/sensitivity_design.log",
        conda:
            CONDA_ENV
        threads: 1
        resources:
            mem_mb=1000,
            runtime=5,
        script:
            "../scripts/sensitivity.py"

    rule sensitivity_shard:
        """One shard of the sensitivity design, evaluated (the part an executor spreads)."""
        input:
            unpack(sensitivity_inputs),
            sheet=SENSITIVITY_SHEET,
            design=rules.sensitivity_design.output.design,
            study_lib=STUDY_LIB,
        output:
            values="results/studies/sensitivity/shards/{shard}.csv",
        log:
            "results/logs/studies/sensitivity_shard_{shard}.log",
        benchmark:
            "results/benchmarks/studies/sensitivity_shard_{shard}.tsv"
        conda:
            CONDA_ENV
        threads: 1
        resources:
            mem_mb=1000,
            # budget 0.2 s a scenario (measured ~7 ms in a shard job, benchmarks/README.md)
            runtime=lambda wc: max(
                5,
                int(sensitivity_sheet().size / sensitivity_sheet().shards * 0.2 / 60)
                + 5,
            ),
        params:
            shards=lambda wc: sensitivity_sheet().shards,
            spectrum=config["spectrum"],
        script:
            "../scripts/sensitivity.py"

    rule sensitivity_indices:
        """The Sobol indices from all shards, with their figure."""
        input:
            sheet=SENSITIVITY_SHEET,
            design=rules.sensitivity_design.output.design,
            shards=lambda wc: expand(
                "results/studies/sensitivity/shards/{shard}.csv",
                shard=range(sensitivity_sheet().shards),
            ),
            style=STYLE,
            plot_lib=LIB_PLOT,
        output:
            indices="results/studies/sensitivity/indices.csv",
            values="results/studies/sensitivity/values.csv",
            png="results/studies/sensitivity/indices.png",
            pdf="results/studies/sensitivity/indices.pdf",
        log:
            "results/logs/studies/sensitivity_indices.log",
        benchmark:
            "results/benchmarks/studies/sensitivity_indices.tsv"
        conda:
            CONDA_ENV
        threads: 1
        resources:
            mem_mb=2000,
            runtime=10,
        script:
            "../scripts/sensitivity.py"

    rule sensitivity:
        """The sensitivity study (target)."""
        input:
            rules.sensitivity_indices.output.indices,
            rules.sensitivity_indices.output.png,


rule studies:
    """Every design study (target; not part of the default target)."""
    input:
        [f"results/studies/{s}/summary.png" for s in STUDY_NAMES],
        rules.floor_map.output.png,
        rules.charts.output.frequency_png,
        rules.charts.output.damping_png,
        [rules.sensitivity_indices.output.png] if SENSITIVITY_SHEET else [],
