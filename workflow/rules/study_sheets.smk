# The design-study sheets (config: studies.sheets, studies.sensitivity), read and checked when
# the DAG of a study target is first built, before any of its jobs runs (schema, then every
# scenario's files, keys and values). The default target and the
# figure targets never read them: parsing them cost every invocation ~0.3-0.5 s (the sheets'
# checks and importing railride.studies / railride.sensitivity with numpy).

STUDIES_CFG = config.get("studies", {})
STUDY_NAMES = list(STUDIES_CFG.get("sheets", []))
SCHEMAS = Path(workflow.basedir) / "workflow" / "schemas"
SENSITIVITY_SHEET = STUDIES_CFG.get("sensitivity")
_SHEETS = {}


def _checked(sheet, schema):
    """``sheet`` (a path) once its YAML passes the schema workflow/schemas/``schema``."""
    import yaml

    with open(sheet, encoding="utf-8") as fh:
        data = yaml.safe_load(fh)
    try:
        check_schema(data, SCHEMAS / schema)
    except ConfigError as exc:
        raise WorkflowError(f"{sheet}: {exc}") from None
    return sheet


def study(name):
    """The study sheet config/studies/<name>.yaml (railride.studies.Study), checked."""
    if name not in _SHEETS:
        from railride.studies import load_study

        sheet = f"config/studies/{name}.yaml"
        _SHEETS[name] = load_study(_checked(sheet, "study.schema.yaml"))
    return _SHEETS[name]


def sensitivity_sheet():
    """The sensitivity sheet (railride.sensitivity.load_sheet), checked."""
    if SENSITIVITY_SHEET not in _SHEETS:
        from railride.sensitivity import load_sheet

        sheet = _checked(SENSITIVITY_SHEET, "sensitivity.schema.yaml")
        _SHEETS[SENSITIVITY_SHEET] = load_sheet(sheet)
    return _SHEETS[SENSITIVITY_SHEET]


def sensitivity_inputs(wildcards):
    """The vehicle's inputs with the files the sensitivity sheet names in their place."""
    inputs = {k: v(wildcards) if callable(v) else v for k, v in VEHICLE_INPUTS.items()}
    return {**inputs, **dict(sensitivity_sheet().files)}
