# Fig. 16 (not in the paper): the time-domain simulator (railride.simulate) against the
# frequency-domain chain: Welch PSD of simulated records vs the analytic PSD, and the ride
# index of records against speed with their statistical uncertainty. Compute -> CSV -> plot,
# like workflow/rules/figures.smk; the data of both panels are in results/data/.

FIG16_TARGETS = figure_outputs("fig16") + ["results/data/fig16_psd.csv"]


rule fig16:
    """Fig. 16: time-domain records against the frequency-domain chain (PSD and ride index)."""
    input:
        **VEHICLE_INPUTS,
        simulate_lib=["src/railride/simulate.py", "src/railride/simcheck.py"],
        style=STYLE,
        plot_lib=LIB_PLOT,
    output:
        psd="results/data/fig16_psd.csv",
        data="results/data/fig16.csv",
        png=report(
            "results/figures/fig16.png",
            caption="../report/fig16.rst",
            category="Figures",
            subcategory="Beyond the paper: time domain",
            labels={"figure": "Fig. 16", "file": "figure (PNG)"},
        ),
        pdf="results/figures/fig16.pdf",
    log:
        "results/logs/fig16.log",
    benchmark:
        "results/benchmarks/fig16.tsv"
    conda:
        CONDA_ENV
    params:
        opts=config["fig16"],
        coherence=config["coherence"],
        spectrum=config["spectrum"],
        reading=FIGURES_AT,
    script:
        "../scripts/timedomain.py"
