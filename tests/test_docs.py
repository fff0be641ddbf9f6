"""Every public callable documents every parameter (numpydoc) and has type hints.

Oracle: the callable's own signature (:func:`inspect.signature`) against the names in its
docstring's ``Parameters`` section, parsed by numpydoc's layout rules (a section title
underlined with dashes; an entry is a line at the section's indentation, ``name : type`` or
``name1, name2 : type``, followed by an indented description). A parameter in the signature
that the section does not name fails, and so does a name in the section that is no longer in
the signature (a stale entry).

The walk: every public module of the package (no leading underscore in its dotted name), the
functions and classes in each ``__all__`` that the module defines, and the public methods a
public class defines itself (functions, static and class methods; properties need a
docstring). A class documents its constructor's parameters in ``Parameters`` or, for a
dataclass or named tuple whose fields are the parameters, ``Attributes``. Parameters with a
leading underscore (private dataclass fields) are not part of the API and not checked.

Further rules: every parameter (but ``self``/``cls``) and every return value is annotated; a
function that returns something (annotation not ``None``) has a ``Returns`` or ``Yields``
section; one whose own body raises (a ``raise X`` statement, not in a nested function) has a
``Raises`` section; a numeric parameter (annotated ``float``, an array, or their unions)
names its unit, in its name's suffix (``f_hz``, ``v_m_s``, ``t_s``, ...) or in its entry's
text (a unit, "dimensionless", "ratio", ...).

numpydoc's own parser (``numpydoc.docscrape``) would give the same sections, but it installs
Sphinx and eleven other packages; the rules above are the part of its format this check needs.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import pkgutil
import re
import textwrap

import pytest

import railride

#: Modules whose import needs an optional extra: checked where the extra is installed.
OPTIONAL = {"railride.explore.app": "bokeh", "railride.explore.server": "bokeh"}

_UNDERLINE = re.compile(r"^\s*-{3,}\s*$")
_ENTRY = re.compile(r"^(?P<names>[*\w][\w*, ]*?)\s*(?::\s*(?P<type>.*))?$")
#: Unit words (or a dimensionless marker) that a numeric parameter's entry may give.
_UNIT = re.compile(
    r"(\bHz\b|\bm/s|km/h|\bm\b|\bs\b|\bkg\b|\bN\b|\bN/m|\bN s/m|\brad\b|cycle/m|\bm\^2|m\^2|"
    r"\bkm\b|\bmm\b|\bdB\b|dimensionless|\bratio\b|\bfraction\b|\bcount\b|\bnumber of\b|"
    r"\bprobability\b|\bpercent|%|\bseconds?\b|\bmetres?\b|\bunit\b|\bunits\b| - |\(-\)|, -$|"
    r"the definition's unit|\bindex\b|\bdegrees?\b|\bMiB\b|any unit|output unit|unit of)"
)
#: Suffixes that carry a unit in a parameter's name (docs/conventions.md).
_UNIT_SUFFIX = re.compile(
    r"(_hz|_m|_m_s|_kmh|_s|_km|_kg|_rad|_cyc_per_m|_m2|_per_hz|_n|_frac|_ratio|_rtol|_atol|"
    r"rtol|atol|_index|_deg)$"
)


def public_modules() -> list[str]:
    names = ["railride"]
    for info in pkgutil.walk_packages(railride.__path__, "railride."):
        if not any(part.startswith("_") for part in info.name.split(".")):
            names.append(info.name)
    return sorted(names)


def sections(doc: str | None) -> dict[str, list[str]]:
    """Lines of each numpydoc section (title underlined with dashes), by title."""
    lines = inspect.cleandoc(doc or "").splitlines()
    out: dict[str, list[str]] = {}
    title = None
    i = 0
    while i < len(lines):
        if i + 1 < len(lines) and lines[i].strip() and _UNDERLINE.match(lines[i + 1]):
            title = lines[i].strip()
            out[title] = []
            i += 2
            continue
        if title is not None:
            out[title].append(lines[i])
        i += 1
    return out


def entries(lines: list[str]) -> dict[str, str]:
    """``{name: text}`` of a Parameters-like section (text = type and description)."""
    body = [line for line in lines if line.strip()]
    if not body:
        return {}
    indent = min(len(line) - len(line.lstrip()) for line in body)
    out: dict[str, str] = {}
    current: list[str] = []
    for line in body:
        if len(line) - len(line.lstrip()) == indent:
            match = _ENTRY.match(line.strip())
            current = []
            if match is None:
                continue
            for name in match["names"].split(","):
                name = name.strip().lstrip("*")
                if name:
                    out[name] = ""
                    current.append(name)
            text = match["type"] or ""
        else:
            text = line.strip()
        for name in current:
            out[name] = (out[name] + " " + text).strip()
    return out


def callables() -> list[tuple[str, object, str]]:
    """``(qualified name, object, kind)`` of every public callable; kind: function, class,
    method, property."""
    found = []
    for modname in public_modules():
        if OPTIONAL.get(modname):
            try:
                importlib.import_module(OPTIONAL[modname])
            except ImportError:
                continue
        module = importlib.import_module(modname)
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            if getattr(obj, "__module__", None) != modname:
                continue  # re-exported: checked where it is defined
            qual = f"{modname}.{name}"
            if inspect.isfunction(obj):
                found.append((qual, obj, "function"))
                continue
            found.append((qual, obj, "class"))
            for attr, member in vars(obj).items():
                if attr.startswith("_"):
                    continue
                if isinstance(member, (staticmethod, classmethod)):
                    found.append((f"{qual}.{attr}", member.__func__, "method"))
                elif inspect.isfunction(member):
                    found.append((f"{qual}.{attr}", member, "method"))
                elif (
                    isinstance(member, property)
                    or hasattr(member, "__set_name__")
                    and (hasattr(member, "func"))
                ):
                    found.append((f"{qual}.{attr}", member, "property"))
    return found


def _is_numeric(annotation: object) -> bool:
    text = annotation if isinstance(annotation, str) else getattr(annotation, "__name__", "")
    text = str(text)
    return bool(re.search(r"\b(float|ArrayLike|NDArray|ndarray)\b", text)) and not re.search(
        r"\b(str|Path|bool|int|Mapping|dict|Sequence\[str|tuple\[str)\b", text
    )


def _own_parameters(obj, kind: str) -> list[inspect.Parameter]:
    """The parameters a caller passes: a class's constructor's (when railride defines one,
    a dataclass's generated ``__init__`` included), a method's without ``self``/``cls``."""
    if kind == "class":
        ours = [c for c in obj.__mro__ if c.__module__.split(".")[0] == "railride"]
        if not any("__init__" in vars(c) or "__new__" in vars(c) for c in ours):
            return []  # e.g. an exception class that keeps Exception's constructor
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    params = [p for p in sig.parameters.values() if not p.name.startswith("_")]
    if kind == "method" and params and params[0].name in ("self", "cls"):
        params = params[1:]
    return params


def problems(qual: str, obj, kind: str) -> list[str]:
    """What is missing in one callable's documentation and hints (empty: nothing)."""
    doc = obj.__doc__
    if not doc and kind == "method":  # documented once on a base class (validation.ClaimContext)
        doc = inspect.getdoc(obj)
    # a dataclass without a docstring gets "Name(field: type, ...)", a named tuple
    # "Name(field, ...)": neither documents anything
    generated = kind == "class" and (doc or "").startswith(f"{obj.__name__}(")
    if not doc or not doc.strip() or generated:
        return [f"{qual}: no docstring"]
    if kind == "property":
        return []
    out = []
    secs = sections(doc)
    documented = entries(secs.get("Parameters", [])) | entries(secs.get("Other Parameters", []))
    if kind == "class":
        documented |= entries(secs.get("Attributes", []))
    params = _own_parameters(obj, kind)
    names = {p.name for p in params}
    for p in params:
        if p.name not in documented:
            out.append(f"{qual}: parameter {p.name!r} not in the docstring's Parameters")
        if p.annotation is inspect.Parameter.empty:
            out.append(f"{qual}: parameter {p.name!r} has no type hint")
        elif (
            _is_numeric(p.annotation)
            and not _UNIT_SUFFIX.search(p.name)
            and not _UNIT.search(documented.get(p.name, ""))
        ):
            out.append(f"{qual}: numeric parameter {p.name!r} does not give its unit")
    if kind != "class":
        for name in documented:
            if name not in names:
                out.append(f"{qual}: documented parameter {name!r} is not in the signature")
        ret = inspect.signature(obj).return_annotation
        if ret is inspect.Signature.empty:
            out.append(f"{qual}: no return type hint")
        elif ret not in (None, "None") and not ({"Returns", "Yields"} & set(secs)):
            out.append(f"{qual}: returns {ret} but has no Returns section")
        if _raises_itself(obj) and "Raises" not in secs:
            out.append(f"{qual}: raises an exception itself but has no Raises section")
    return out


def _raises_itself(func) -> bool:
    """Whether the function's own body (not a nested function) has a ``raise X`` statement."""
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(func)))
    except (OSError, TypeError, SyntaxError):
        return False
    stack = list(tree.body[0].body)
    while stack:
        node = stack.pop()
        if isinstance(node, ast.Raise) and node.exc is not None:
            return True
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
            stack.extend(ast.iter_child_nodes(node))
    return False


CALLABLES = callables()


def test_walk_finds_the_public_api():
    """The walk itself: it sees the functions and methods a user calls (a walk that found
    nothing would pass every check below)."""
    names = {qual for qual, _, _ in CALLABLES}
    for expected in (
        "railride.replication.claims.load_claims",
        "railride.parameter_files.load_vehicle",
        "railride.response.output_psd",
        "railride.transfer.wheel_transfer",
        "railride.track.TrackSpectrum",
        "railride.grid.FrequencyGrid",
    ):
        assert expected in names
    assert len(CALLABLES) > 200


def test_parser_reads_numpydoc_parameters():
    """The section parser on a docstring with grouped names, types and a stale entry."""

    def f(a_hz: float, b: int, *args: int, **kwargs: int) -> None:
        """One line.

        Parameters
        ----------
        a_hz, b : float
            Frequency, Hz.
        *args : int
            More.
        c : int
            Not a parameter.

        Returns
        -------
        None
        """

    found = problems("f", f, "function")
    assert found == [
        "f: parameter 'kwargs' not in the docstring's Parameters",
        "f: documented parameter 'c' is not in the signature",
    ]


def test_checker_flags_generated_docstrings_and_missing_units():
    @dataclasses.dataclass
    class Bare:
        speed: float

    @dataclasses.dataclass
    class Doc:
        """A thing.

        Attributes
        ----------
        speed : float
            How fast.
        """

        speed: float

    Doc.__module__ = "railride.example"  # the walk checks constructors railride defines
    assert problems("Bare", Bare, "class") == ["Bare: no docstring"]
    assert problems("Doc", Doc, "class") == [
        "Doc: numeric parameter 'speed' does not give its unit"
    ]


@pytest.mark.parametrize("qual,obj,kind", CALLABLES, ids=[q for q, _, _ in CALLABLES])
def test_public_callable_is_documented(qual, obj, kind):
    found = problems(qual, obj, kind)
    assert not found, "\n".join(found)
