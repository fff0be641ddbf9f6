# The declared readings of the paper (railride.replication.readings.LEVELS) scanned jointly: every claim of
# data/targets/claims.csv in every reading of the full factorial, identification first, the
# selection noise of the scores and each claim's class with the side-wall y continuous ->
# results/readings/*.csv, the scan figure and the Markdown that results/validation.md includes.

# The scoring, noise and region modules (railride.replication: selection, noise, regions).
SELECTION_LIB = [
    f"src/railride/replication/{m}.py" for m in ("selection", "noise", "regions")
]


rule readings:
    """Every claim in every declared reading of the paper (the readings scan): tables, figure
    and the Markdown section of the validation page."""
    input:
        vehicle=config["vehicle"],
        modes=config["modes"],
        points=config["points"],
        claims="data/targets/claims.csv",
        claim_labels="data/targets/claim_labels.csv",
        sentences="data/targets/sentences.csv",
        style=STYLE,
        lib=LIB_COMPUTE + LIB_PLOT + VALIDATION_LIB + READINGS_LIB + SELECTION_LIB,
    output:
        scan="results/readings/scan.csv",
        scores="results/readings/scores.csv",
        verdicts="results/readings/verdicts.csv",
        y_scan="results/readings/y_scan.csv",
        y_joint="results/readings/y_joint.csv",
        noise="results/readings/noise.csv",
        headline="results/readings/headline.md",
        summary="results/readings/summary.md",
        data="results/data/readings.csv",
        png=report(
            "results/figures/readings.png",
            caption="../report/readings.rst",
            category="Validation",
            labels={"figure": "readings scan"},
        ),
        pdf="results/figures/readings.pdf",
    log:
        "results/logs/readings.log",
    benchmark:
        "results/benchmarks/readings.tsv"
    # the chain readings -> validation -> verdict is the longest: start it first
    priority: 10
    conda:
        CONDA_ENV
    params:
        y_scan=config["readings"]["y_scan"],
        # the joint y scan (every combination of the other levels, the 1 m/s speed grid):
        # a coarser grid, the fine one is y_scan at the default reading
        y_joint={"min_m": 0.1, "max_m": 1.69, "step_m": 0.2, "speed_step_m_s": "1"},
        seed=20,  # bootstrap, split halves and chance draws of railride.replication.noise
    script:
        "../scripts/readings.py"
