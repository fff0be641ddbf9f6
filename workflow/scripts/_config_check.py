"""Checks of config/config.yaml that the JSON schema cannot express, run when the Snakefile loads.

The schema (``workflow/schemas/config.schema.yaml``) types and bounds every key, but it lets
NaN through (NaN compares false with every bound) and cannot relate keys to each other or to
the input files. :func:`check_config` closes those holes before any job runs; each problem is
one :class:`ConfigError` naming the config key, its value and what is expected:

* no NaN or infinity anywhere;
* bands with ``f_min_hz < f_max_hz`` (``psd``, ``fig09``, ``ride``);
* ``ride.speeds``: ``min_m_s < max_m_s`` and at most ``railride._checks.MAX_SPEEDS`` speeds
  (the CLI's cap), so a tiny ``step_m_s`` cannot start a sweep of millions of speeds;
* the vehicle, modes and points files load (the error names the file, row and column);
* every point named by a figure is in the points file, ``table3.mode`` is in the modes file;
* the track spectrum loads and covers n = f/v for every band and speed that uses it;
* ``readings.figures_at`` names known factors and levels (:func:`figures_settings`).

The file checks import railride; where it cannot be imported (Snakemake run from another
environment) they are skipped with a note, and the jobs report the same problems.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from pathlib import Path

from railride.units import KMH_PER_M_S

__all__ = ["ConfigError", "check_config", "check_schema", "figures_settings"]

#: Speeds per sweep without railride importable (railride._checks.MAX_SPEEDS otherwise).
_FALLBACK_MAX_SPEEDS = 100_000


class ConfigError(ValueError):
    """A config value that cannot work; the message names the key."""


def check_schema(config: Mapping, schema_path: str | Path) -> None:
    """Check ``config`` against the JSON schema (draft 2020-12) at ``schema_path``.

    The schema sets no defaults and refers only to its own ``$defs``, so the validator of the
    ``jsonschema`` package alone does what ``snakemake.utils.validate`` does here, without
    importing pandas (which that function imports to see whether the data are a data frame:
    ~0.3 s of every Snakemake invocation, before any job starts).

    Raises
    ------
    ConfigError
        For the first problem (by key path): the key, its value and the schema's message.
    """
    import jsonschema
    import yaml

    with open(schema_path, encoding="utf-8") as fh:  # libyaml's loader where installed: ~10x
        schema = yaml.load(fh, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    errors = sorted(
        jsonschema.Draft202012Validator(schema).iter_errors(config),
        key=lambda e: [str(k) for k in e.absolute_path],
    )
    if errors:
        e = errors[0]
        key = ".".join(str(k) for k in e.absolute_path) or "(the whole file)"
        raise ConfigError(f"key {key!r}: {e.message} (schema {Path(schema_path).name})")


def _fail(key: str, value: object, expected: str) -> ConfigError:
    return ConfigError(f"config key {key!r} = {value!r}: {expected}")


def _walk(node: object, key: str = ""):
    if isinstance(node, Mapping):
        for k, v in node.items():
            yield from _walk(v, f"{key}.{k}" if key else str(k))
    elif isinstance(node, (list, tuple)):
        for i, v in enumerate(node):
            yield from _walk(v, f"{key}[{i}]")
    else:
        yield key, node


def _check_finite(config: Mapping) -> None:
    for key, value in _walk(config):
        if isinstance(value, float) and not math.isfinite(value):
            raise _fail(key, value, "expected a finite number (NaN and infinity are refused)")


def _check_bands(config: Mapping) -> None:
    for section in ("psd", "fig09", "ride"):
        part = config.get(section) or {}
        lo, hi = part.get("f_min_hz"), part.get("f_max_hz")
        if lo is not None and hi is not None and not lo < hi:
            raise _fail(f"{section}.f_min_hz", lo, f"expected < {section}.f_max_hz = {hi!r} (Hz)")


def _max_speeds() -> int:
    try:
        from railride._checks import MAX_SPEEDS
    except ImportError:
        return _FALLBACK_MAX_SPEEDS
    return MAX_SPEEDS


def _max_speed_m_s() -> float:
    """The engine's speed limit (railride._checks.MAX_SPEED_M_S; 600 km/h without railride)."""
    try:
        from railride._checks import MAX_SPEED_M_S
    except ImportError:
        return 600.0 / KMH_PER_M_S
    return MAX_SPEED_M_S


def _sweep_speeds(config: Mapping) -> list[float]:
    """The speeds of the ride sweeps (m/s), as railride.ride.speed_grid makes them."""
    s = config["ride"]["speeds"]
    lo, hi, step = s["min_m_s"], s["max_m_s"], s["step_m_s"]
    if not lo < hi:
        raise _fail("ride.speeds.min_m_s", lo, f"expected < ride.speeds.max_m_s = {hi!r} (m/s)")
    v_max = _max_speed_m_s()
    for key, v in (("max_m_s", hi), *((f"include_m_s[{i}]", x) for i, x in enumerate(s.get("include_m_s", [])))):  # fmt: skip
        if v > v_max:
            raise _fail(
                f"ride.speeds.{key}",
                v,
                f"expected <= {v_max:.6g} m/s ({v_max * KMH_PER_M_S:g} km/h, the engine's limit)",
            )
    count = math.floor((hi - lo) / step + 1e-9) + 1 + len(s.get("include_m_s", []))
    cap = _max_speeds()
    if count > cap:
        raise _fail(
            "ride.speeds.step_m_s",
            step,
            f"gives {count} speeds from {lo!r} to {hi!r} m/s; at most {cap} are allowed "
            f"(a step >= {(hi - lo) / (cap - 1):.3g} m/s)",
        )
    return [lo, hi, *s.get("include_m_s", [])]


def _load(key: str, value: object, function, *args):
    try:
        return function(*args)
    except (ValueError, TypeError, OSError) as exc:
        raise ConfigError(f"config key {key!r} = {value!r}: {exc}") from None


def _check_files(config: Mapping, speeds_m_s: list[float]) -> None:
    try:
        from railride import track
        from railride.parameters import load_modes, load_points, load_vehicle
    except ImportError as exc:
        print(
            f"note: railride not importable ({exc}): the config's files were not checked "
            "at load time (the jobs will)",
            file=sys.stderr,
        )
        return
    vehicle_path, modes_path, points_path = config["vehicle"], config["modes"], config["points"]
    _load("modes", modes_path, load_modes, Path(modes_path))
    vehicle = _load("vehicle", vehicle_path, load_vehicle, Path(vehicle_path), Path(modes_path))
    points = _load("points", points_path, load_points, Path(points_path), vehicle)

    for section, part in config.items():
        if not (section.startswith("fig") and isinstance(part, Mapping)):
            continue
        for fld in ("point", "points"):
            if fld not in part:
                continue
            names = part[fld] if fld == "points" else [part[fld]]
            unknown = [n for n in names if n not in points]
            if unknown:
                raise _fail(
                    f"{section}.{fld}",
                    part[fld],
                    f"point(s) {unknown} not in the points file {points_path} "
                    f"(it has {', '.join(points)})",
                )

    mode = config["table3"]["mode"]
    if mode["order"] > len(vehicle.modes_of(mode["kind"])):
        listed = "; ".join(
            f"{kind} {', '.join(str(m.order) for m in vehicle.modes_of(kind)) or 'none'}"
            for kind in ("bending", "torsion")
        )
        raise _fail(
            "table3.mode", dict(mode), f"not in the modes file {modes_path} (it lists {listed})"
        )

    spectrum = _load("spectrum", config["spectrum"], track.by_name, config["spectrum"])
    psd = config["psd"]
    uses = [
        ("ride.f_min_hz-ride.f_max_hz at ride.speeds", config["ride"], speeds_m_s),
        (
            "psd.f_min_hz-psd.f_max_hz at psd.v_kmh and fig05.speeds_kmh",
            psd,
            [v / KMH_PER_M_S for v in [psd["v_kmh"], *config["fig05"]["speeds_kmh"]]],
        ),
        ("fig09.f_min_hz-fig09.f_max_hz at fig09.v_kmh", config["fig09"], [config["fig09"]["v_kmh"] / KMH_PER_M_S]),
    ]  # fmt: skip
    for where, band, speeds in uses:
        _load(
            "spectrum",
            config["spectrum"],
            track.check_coverage,
            spectrum,
            (band["f_min_hz"], band["f_max_hz"]),
            speeds,
            where,
        )


def check_config(config: Mapping) -> None:
    """Refuse a configuration that passes the schema but cannot run (see the module text).

    Paths in the config are relative to the working directory (Snakemake's ``--directory``).

    Raises
    ------
    ConfigError
        Naming the config key, its value and what is expected.
    """
    _check_finite(config)
    _check_bands(config)
    speeds = _sweep_speeds(config)
    _check_files(config, speeds)
    figures_settings(config)


def figures_settings(config: Mapping) -> tuple[dict | None, str, dict]:
    """The reading the figures are computed at, and the ride index and sweep settings it implies.

    ``readings.figures_at`` (null, ``default``, ``pipeline`` or ``{factor: level}``) is parsed by
    :func:`railride.replication.readings.parse_reading`. With a reading, the figures' ride index is the
    reading's (:data:`railride.replication.readings.RIDE_DEFINITION_OF`) and the sweep's speed step the
    reading's when ``figures_at`` is a name or names ``speed_step_m_s``; the vehicle, points and
    spectrum are applied by the jobs (workflow/scripts/_common.py). Without one, the config's
    ``ride_index`` and ``ride`` as they are.

    Returns
    -------
    (dict or None, str, dict)
        The reading as ``{factor: level}`` (the jobs' ``reading`` param), the ride-index key,
        the ``ride`` section to use.

    Raises
    ------
    ConfigError
        Naming ``readings.figures_at``, the factor and the value.
    """
    spec = (config.get("readings") or {}).get("figures_at")
    ride = dict(config["ride"])
    if spec is None:
        return None, config["ride_index"], ride
    from railride.replication import readings as R

    try:
        reading = R.parse_reading(spec, "readings.figures_at")
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"config key {exc}") from None
    if isinstance(spec, str) or "speed_step_m_s" in spec:
        ride["speeds"] = {**ride["speeds"], "step_m_s": reading.value("speed_step_m_s")}
    return reading.as_dict(), R.RIDE_DEFINITION_OF[reading.ride_index], ride
