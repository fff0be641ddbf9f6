# The verdict chain, one job (it is the default target's longest chain, and one process imports
# the libraries once): the declared readings of the paper (railride.replication.readings.LEVELS)
# scanned jointly (every claim of data/targets/claims.csv in every reading of the full
# factorial, identification first, the selection noise of the scores and each claim's class
# with the side-wall y continuous -> results/readings/*.csv and the scan figure), then the
# paper's claims against our results (railride.replication.claims) at the pipeline's inputs and
# at the default reading of the scan (results/validation.csv, .md with the scan's section,
# .html), then the verdict table and the report's headline counts (results/report/).
#
# The HTML report (`snakemake --report results/report.html`) opens on workflow/report/workflow.rst
# (the Snakefile's global `report:`), short enough to fit the report's window; it includes the
# headline counts written here (results/report/summary.rst). The verdict table is a report
# item of its own (category Validation).

# The scoring, noise and region modules (railride.replication: selection, noise, regions).
SELECTION_LIB = [
    f"src/railride/replication/{m}.py" for m in ("selection", "noise", "regions")
]


rule validation:
    """The readings scan (every claim in every declared reading of the paper: tables, figure,
    the scan's section of the validation page), the paper's claims against this replication
    (results/validation.csv, .md, .html) and the verdict table with the landing page's
    headline counts (results/report/)."""
    input:
        vehicle=config["vehicle"],
        modes=config["modes"],
        points=config["points"],
        spectrum_csv=spectrum_files,
        claims=CLAIMS,
        claim_labels="data/targets/claim_labels.csv",
        sentences="data/targets/sentences.csv",
        style=STYLE,
        lib=LIB_COMPUTE
        + LIB_PLOT
        + LIB_REPORT
        + VALIDATION_LIB
        + READINGS_LIB
        + SELECTION_LIB,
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
        validation_csv="results/validation.csv",
        validation_md=report(
            "results/validation.md",
            caption="../report/validation.rst",
            category="Validation",
            labels={"table": "claims (Markdown)"},
        ),
        validation_html=report(
            "results/validation.html",
            caption="../report/validation.rst",
            category="Validation",
            labels={"table": "claims (HTML)"},
        ),
        verdict_csv="results/report/verdict.csv",
        verdict_html=report(
            "results/report/verdict.html",
            caption="../report/verdict.rst",
            category="Validation",
            labels={"table": "verdict (one row a claim)"},
        ),
        verdict_summary="results/report/summary.rst",
    log:
        "results/logs/validation.log",
    benchmark:
        "results/benchmarks/validation.tsv"
    # the longest job of the default target: start it first
    priority: 10
    conda:
        CONDA_ENV
    params:
        y_scan=config["readings"]["y_scan"],
        # the joint y scan (every combination of the other levels, the 1 m/s speed grid):
        # a coarser grid, the fine one is y_scan at the default reading
        y_joint={"min_m": 0.1, "max_m": 1.69, "step_m": 0.2, "speed_step_m_s": "1"},
        seed=20,  # bootstrap, split halves and chance draws of railride.replication.noise
        spectrum=config["spectrum"],
        ride_index=config["ride_index"],
        speeds=config["ride"]["speeds"],
    script:
        "../scripts/validation.py"


ALL_TARGETS += rules.validation.output
