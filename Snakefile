# railride: replication of the Shinkansen series-100 car-body flexibility / ride comfort study.
#
#   .venv/bin/snakemake --cores 2            # everything (figures 3-16, Table 3, validation)
#   .venv/bin/snakemake --cores 2 fig13      # one figure (results/figures/fig13.png/.pdf)
#   .venv/bin/snakemake --report results/report.html   # opens on workflow/report/workflow.rst
#   .venv/bin/snakemake --cores 2 study_damping   # design studies: README "Design studies"
#
# Rules call the library through thin scripts in workflow/scripts/; every number that shapes
# a result comes from config/config.yaml (validated against workflow/schemas/), a rule's
# params or a tracked input file.

import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import min_version

# the workflow's helpers: workflow/scripts/_config_check.py checks the config (the schema, and
# what the schema cannot express, in workflow/rules/common.smk)
sys.path.insert(0, str(Path(workflow.basedir) / "workflow" / "scripts"))
from _config_check import ConfigError, check_schema

min_version("9.0")


configfile: "config/config.yaml"


try:
    check_schema(config, Path(workflow.basedir) / "workflow/schemas/config.schema.yaml")
except ConfigError as exc:
    raise WorkflowError(f"invalid configuration (schema validation): {exc}") from None


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/items.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/validation.smk"
include: "workflow/rules/study_sheets.smk"
include: "workflow/rules/studies.smk"  # separate targets (README "Design studies")


rule all:
    """The replication: Figs. 3-16, Table 3, the readings scan and the validation pages."""
    default_target: True
    input:
        ALL_TARGETS,
