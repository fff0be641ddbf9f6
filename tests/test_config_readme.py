"""config/README.md: every key of the config described, and the file up to date with the schema.

Oracles: config/config.yaml itself (every key it sets, found by walking the YAML, has a row)
and the renderer's own output (the tracked README is what it writes today).
"""

import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "workflow" / "scripts"))

import config_readme


def _config_keys(node, prefix=""):
    for key, value in node.items():
        path = f"{prefix}{key}"
        yield path
        if isinstance(value, dict):
            yield from _config_keys(value, path + ".")
        elif isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            for entry in value:
                yield from _config_keys(entry, path + "[].")


def _rows():
    schema = yaml.safe_load(config_readme.SCHEMA.read_text())
    config = yaml.safe_load(config_readme.CONFIG.read_text())
    return schema, config, config_readme.rows(schema, config)


def test_every_key_of_the_config_has_a_described_row():
    _, config, rows = _rows()
    described = {key for key, _, _, desc in rows if desc}
    missing = sorted(set(_config_keys(config)) - described)
    assert not missing, f"keys without a description in the schema: {missing}"


def test_every_key_of_the_schema_has_a_description():
    undescribed = [key for key, _, _, desc in _rows()[2] if not desc]
    assert not undescribed, f"add a description to the schema for: {undescribed}"


def test_readme_is_the_rendered_schema():
    schema, config, _ = _rows()
    text = config_readme.README.read_text()
    assert text == config_readme.render(schema, config), (
        "config/README.md is out of date: .venv/bin/python workflow/scripts/config_readme.py"
    )
    assert "| `ride.speeds.step_m_s` | `0.25` |" in text  # a nested key with its value
