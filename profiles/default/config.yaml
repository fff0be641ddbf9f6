# The workflow's default profile: Snakemake reads profiles/default/ beside the Snakefile on
# every run (`--workflow-profile none` turns it off; a `--profile`, e.g. workflow/profiles/slurm,
# adds to it).
#
# The greedy job scheduler: with the ILP scheduler (Snakemake's default when pulp is
# installed) every scheduling round that has more ready jobs than cores, and the first, runs
# the CBC solver in a process of its own, ~0.3-1 s of wall time each on this workflow's
# handful of jobs, about a tenth of the default target (benchmarks/README.md, "The
# pipeline under 10 s"). No rule here competes for a resource the ILP could share better.
scheduler: greedy
