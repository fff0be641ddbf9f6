# The HTML report (`snakemake --report results/report.html`): its landing page is
# workflow/report/workflow.rst (the Snakefile's global `report:`), short enough to fit the
# report's window; it includes the headline counts written here (results/report/summary.rst).
# The verdict table is a report item of its own (category Validation).


rule verdict:
    """The verdict table of the last run (CSV, and HTML for the report) and the landing page's
    headline counts (results/report/summary.rst)."""
    input:
        validation="results/validation.csv",
        claims=CLAIMS,
        lib=LIB_REPORT,
    output:
        csv="results/report/verdict.csv",
        html=report(
            "results/report/verdict.html",
            caption="../report/verdict.rst",
            category="Validation",
            labels={"table": "verdict (one row a claim)"},
        ),
        summary="results/report/summary.rst",
    log:
        "results/logs/verdict.log",
    conda:
        CONDA_ENV
    script:
        "../scripts/verdict.py"


ALL_TARGETS += rules.verdict.output
