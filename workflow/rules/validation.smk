# The paper's claims (data/targets/claims.csv) against our results (railride.replication.claims) at the
# pipeline's inputs and at the default reading of the readings scan: results/validation.csv,
# results/validation.md (with the scan's section) and results/validation.html.


rule validation:
    """The paper's claims against this replication: results/validation.csv, .md and .html."""
    input:
        vehicle=config["vehicle"],
        modes=config["modes"],
        points=config["points"],
        spectrum_csv=spectrum_files,
        claims="data/targets/claims.csv",
        scan=rules.readings.output.scan,
        summary=rules.readings.output.summary,
        headline=rules.readings.output.headline,
        lib=LIB_COMPUTE + VALIDATION_LIB + READINGS_LIB + SELECTION_LIB,
    output:
        csv="results/validation.csv",
        md=report(
            "results/validation.md",
            caption="../report/validation.rst",
            category="Validation",
            labels={"table": "claims (Markdown)"},
        ),
        html=report(
            "results/validation.html",
            caption="../report/validation.rst",
            category="Validation",
            labels={"table": "claims (HTML)"},
        ),
    log:
        "results/logs/validation.log",
    benchmark:
        "results/benchmarks/validation.tsv"
    conda:
        CONDA_ENV
    params:
        spectrum=config["spectrum"],
        ride_index=config["ride_index"],
        speeds=config["ride"]["speeds"],
    script:
        "../scripts/validation.py"
