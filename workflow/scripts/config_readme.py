"""config/README.md from the config schema's descriptions (workflow/schemas/config.schema.yaml).

    .venv/bin/python workflow/scripts/config_readme.py          # rewrite config/README.md
    .venv/bin/python workflow/scripts/config_readme.py --check  # exit 1 if it is out of date

Every key of the schema, nested keys as ``parent.child``, with the value config/config.yaml
gives it, what the schema allows, and its description; tests/test_config_readme.py checks
that the README is this script's output and that no key lacks a description. Not a rule of
the workflow: the README is a tracked file, rendered by hand after a schema change.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
CONFIG = ROOT / "config" / "config.yaml"
README = ROOT / "config" / "README.md"

HEADER = """# Configuration

`config/config.yaml` holds every number that shapes a result of the workflow; Snakemake
validates it against `workflow/schemas/config.schema.yaml` when the Snakefile loads (unknown
keys are refused, every value is typed and bounded), and `workflow/scripts/_config_check.py`
checks what a schema cannot (min < max, the size of a sweep, point names present in the points
file, spectrum coverage). Another config: `snakemake --configfile my.yaml` (its keys override
these).

This file is generated from the schema's descriptions by `workflow/scripts/config_readme.py`
(do not edit it by hand; a test checks that it is up to date).

| key | in config.yaml | allowed | description |
|---|---|---|---|
"""


def _resolve(node: dict, schema: dict) -> dict:
    """``node`` with a local ``$ref`` merged in (its own keys win, e.g. a description)."""
    while "$ref" in node:
        ref = node["$ref"]
        target = schema
        for part in ref.removeprefix("#/").split("/"):
            target = target[part]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def _allowed(node: dict, schema: dict) -> str:
    """What the schema allows, in words."""
    if "anyOf" in node:
        return " or ".join(_allowed(_resolve(a, schema), schema) for a in node["anyOf"])
    if "enum" in node:
        return "one of " + ", ".join(f"`{v}`" for v in node["enum"])
    kind = node.get("type", "object" if "properties" in node else "")
    kind = " or ".join(kind) if isinstance(kind, list) else kind
    bounds = []
    for key, sign in (
        ("exclusiveMinimum", ">"),
        ("minimum", ">="),
        ("exclusiveMaximum", "<"),
        ("maximum", "<="),
    ):
        if key in node:
            bounds.append(f"{sign} {node[key]:g}")
    if "pattern" in node:
        bounds.append(f"matching `{node['pattern']}`")
    if kind == "array":
        items = _resolve(node.get("items", {}), schema)
        size = []
        if "minItems" in node:
            size.append(f"at least {node['minItems']}")
        if "maxItems" in node:
            size.append(f"at most {node['maxItems']}")
        inner = _allowed(items, schema) if items else "values"
        text = f"list of {inner}" + (f" ({', '.join(size)})" if size else "")
        return text + (", no repeats" if node.get("uniqueItems") else "")
    return " ".join([kind, ", ".join(bounds)]).strip() or "any"


def _value(config: object, path: list[str]) -> str:
    node = config
    if any(key.endswith("[]") for key in path):
        return ""  # a key of each list entry: the list's row shows the values
    for key in path:
        if not isinstance(node, dict) or key not in node:
            return "(not set)"
        node = node[key]
    if isinstance(node, dict):
        return ""
    return f"`{json.dumps(node)}`"


def rows(schema: dict, config: dict) -> list[tuple[str, str, str, str | None]]:
    """(key, value in config, allowed, description) for every key the schema declares.

    Parameters
    ----------
    schema : dict
        The config schema (JSON Schema as loaded from YAML).
    config : dict
        The config whose values are shown.

    Returns
    -------
    list of tuple
        Depth first, in the schema's order; ``description`` None where the schema has none.
    """
    out: list[tuple[str, str, str, str | None]] = []

    def walk(node: dict, path: list[str]) -> None:
        for key, child in (node.get("properties") or {}).items():
            child = _resolve(child, schema)
            here = [*path, key]
            nested = "properties" in child
            allowed = "mapping of the keys below" if nested else _allowed(child, schema)
            desc = child.get("description")
            desc = " ".join(desc.split()) if isinstance(desc, str) else None
            out.append((".".join(here), _value(config, here), allowed, desc))
            if nested:
                walk(child, here)
            items = _resolve(child.get("items", {}), schema)
            if child.get("type") == "array" and "properties" in items:
                walk(items, [*here[:-1], f"{key}[]"])  # the keys of each list entry

    walk(schema, [])
    return out


def render(schema: dict, config: dict) -> str:
    """The README text (Markdown).

    Parameters
    ----------
    schema, config : dict
        As for :func:`rows`.

    Returns
    -------
    str
    """

    def cell(text: str | None) -> str:
        return (text or "").replace("|", "\\|")

    body = "".join(
        f"| `{key}` | {cell(value)} | {cell(allowed)} | {cell(desc)} |\n"
        for key, value, allowed, desc in rows(schema, config)
    )
    return HEADER + body


def main(argv: list[str]) -> int:
    schema = yaml.safe_load(SCHEMA.read_text())
    config = yaml.safe_load(CONFIG.read_text())
    text = render(schema, config)
    if "--check" in argv:
        if not README.exists() or README.read_text() != text:
            print(f"{README.relative_to(ROOT)} is out of date: run {Path(__file__).name}")
            return 1
        return 0
    README.write_text(text)
    print(f"wrote {README.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
