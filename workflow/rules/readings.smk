# The declared readings of the paper (railride.replication.readings.LEVELS) scanned jointly: every claim of
# data/targets/claims.csv in every reading of the full factorial -> results/readings/*.csv,
# the scan figure and the Markdown section that results/validation.md includes.


rule readings:
    """Every claim in every declared reading of the paper (the readings scan): tables, figure
    and the Markdown section of the validation page."""
    input:
        vehicle=config["vehicle"],
        modes=config["modes"],
        points=config["points"],
        claims="data/targets/claims.csv",
        claim_labels="data/targets/claim_labels.csv",
        style=STYLE,
        lib=LIB_COMPUTE + LIB_PLOT + VALIDATION_LIB + READINGS_LIB,
    output:
        scan="results/readings/scan.csv",
        scores="results/readings/scores.csv",
        verdicts="results/readings/verdicts.csv",
        y_scan="results/readings/y_scan.csv",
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
    conda:
        CONDA_ENV
    params:
        y_scan=config["readings"]["y_scan"],
    script:
        "../scripts/readings.py"
