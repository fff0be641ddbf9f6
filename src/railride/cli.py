"""Command-line interface: ``railride <command> ...``.

Commands write plain CSV (atomically, through :mod:`railride.io`: to a temporary file renamed
into place) so that an interrupted run never leaves a half-written result behind.

Every command gets the same handling for free: options whose destination is ``out`` or
``csv`` (or starts with ``out_``) are checked as output paths before anything is computed,
and any ParameterError, ValueError, TypeError, OSError or ImportError (a missing optional
package: ``railride[explore]``) becomes one line on stderr,
``railride <command>: error: ...``, with exit status 2 (set ``RAILRIDE_TRACEBACK=1`` to see
the traceback instead). Usage errors print one line as well.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING

from . import __version__, budget, cli_measured, io, progress
from ._checks import ParameterError, parse_range
from ._cli_options import (
    _add_command,
    _chart_options,
    _data_options,
    _explore_options,
    _Help,
    _map_options,
    _modes_options,
    _number,
    _out_arg,
    _Parser,
    _psd_options,
    _simulate_options,
    _sweep_options,
)
from .units import kmh_to_m_s

if TYPE_CHECKING:  # pandas costs ~0.7 s to import: only the commands that compute need it
    import pandas

__all__ = ["build_parser", "main", "write_csv_atomic"]

#: Destinations of output-path options checked before a command runs (plus ``out_*``).
OUTPUT_DESTS = ("out", "csv", "summary", "worst_out", "minimum_out")


def write_csv_atomic(
    frame: pandas.DataFrame, path: str | Path, float_format: str = "%.10g"
) -> None:
    """Write ``frame`` to ``path`` atomically (:func:`railride.io.write_csv`).

    A target that exists and is not a regular file (``/dev/null``, a FIFO) is written to
    directly.

    Parameters
    ----------
    frame : DataFrame
        The table.
    path : str or Path
        The file.
    float_format : str
        ``printf`` format of the floats.

    Raises
    ------
    railride.io.OutputError
        (an ``OSError``) naming ``path`` and the reason.
    """
    io.write_csv(frame, path, float_format, progress.printer(f"writing {path}", "rows"))


def _default_vehicle(args) -> None:
    """``args.vehicle`` set to the packaged series-100 car where no ``--vehicle`` was given."""
    if getattr(args, "vehicle", "") is None:
        from .datafiles import DEFAULT_VEHICLE, data_path

        args.vehicle = str(data_path(DEFAULT_VEHICLE))


def _build(args):
    from .model import build_model
    from .parameters import with_overrides

    plausibility = not getattr(args, "allow_implausible", False)
    if args.rigid and (args.n_bending is not None or args.n_torsion is not None):
        raise ValueError(
            "--rigid with --n-bending/--n-torsion: give one or the other "
            "(--rigid is --n-bending 0 --n-torsion 0)"
        )
    from .parameters import default_modes_path, load_vehicle

    # --rigid asks for the rigid body explicitly: no modes file needed then (one found is read)
    no_modes = args.modes is None and not default_modes_path(args.vehicle).exists()
    vehicle = load_vehicle(
        args.vehicle,
        args.modes,
        rigid=args.rigid and no_modes,
        plausibility=plausibility,
        equipment=args.equipment,
    )
    if vehicle.mode_set is not None:  # say what was read, and which rigid-body modes dropped
        print(f"railride: {vehicle.mode_set.message()}", file=sys.stderr)
    if args.set:
        overrides = {}
        for item in args.set:
            name, sep, value = item.partition("=")
            if not sep or not name.strip():
                raise ValueError(
                    f"--set {item!r}: expected NAME=VALUE, e.g. ks=1.5e6 or bending1.f_hz=9.22"
                )
            overrides[name.strip()] = value.strip()
        vehicle = with_overrides(vehicle, overrides)
    model = (
        build_model(vehicle, 0, 0)
        if args.rigid
        else build_model(vehicle, args.n_bending, args.n_torsion)
    )
    for item in args.set:  # a mode changed but not in the model would be silently ignored
        name = item.partition("=")[0].strip().partition(".")[0]
        for kind, used in (("bending", model.n_bending), ("torsion", model.n_torsion)):
            order = name[len(kind) :]
            if name.startswith(kind) and order.isdigit() and int(order) > used:
                raise ValueError(
                    f"--set {item!r}: the model uses {used} {kind} mode(s) "
                    "(--rigid, --n-bending, --n-torsion), so this change would have no effect"
                )
        if (
            vehicle.mode_set is not None
            and not model.n_tabulated
            and name in vehicle.mode_set.names
        ):
            raise ValueError(
                f"--set {item!r}: the rigid car body (--rigid) leaves out the tabulated modes, "
                "so this change would have no effect"
            )
    if not plausibility:  # outside the ranges: the eigen-analysis must still be a vehicle's
        _checked_modes(model)
    return model


def _checked_modes(model):
    """:func:`railride.frf.modes`, which refuses (ValueError) an eigen-analysis that is not
    that of a vehicle on its suspension (non-positive w^2, negative damping)."""
    import numpy as np

    from .frf import modes

    with np.errstate(all="ignore"):  # reported by modes' own check, not as numpy warnings
        return modes(model)


def _cmd_modes(args) -> int:
    model = _build(args)
    table = _checked_modes(model)
    if args.out:
        write_csv_atomic(table, args.out)
    kind = (
        "rigid"
        if model.is_rigid
        else f"flexible ({model.n_tabulated} tabulated modes)"
        if model.n_tabulated
        else f"flexible ({model.n_bending} bending, {model.n_torsion} torsion)"
    )
    print(f"{model.vehicle.source}: {model.n_dof} modes, {kind} car body")
    import pandas as pd

    shown = table.copy()  # formatted as text first: to_string prints NaN before a formatter
    shown["f_damped_hz"] = [
        "overdamped" if pd.isna(v) else f"{v:9.3f}" for v in table["f_damped_hz"]
    ]
    with pd.option_context("display.width", 120, "display.max_rows", 500):
        print(
            shown.to_string(
                index=False,
                formatters={"f_undamped_hz": "{:9.3f}".format, "zeta": "{:7.4f}".format},
            )
        )
    return 0


def _parse_points(text: str, points_csv: str | None, vehicle):
    """Points from "A;F;20.0,1.2": names from the points file, or x,y in m."""
    from .parameters import FloorPoint, load_points

    named = load_points(points_csv, vehicle) if points_csv else {}
    chosen = {}
    for item in (t.strip() for t in text.split(";")):
        if not item:
            continue
        if item in named:
            chosen[item] = named[item]
            continue
        try:
            x, y = (float(t) for t in item.split(","))
        except ValueError:
            raise ValueError(
                f"--points item {item!r}: expected a point name from {sorted(named)} or 'x,y' in m"
            ) from None
        if not 0.0 <= x <= vehicle.L:
            raise ValueError(
                f"--points item {item!r}: x = {x:g} m, expected 0 <= x <= L = {vehicle.L:g} m"
            )
        x, y = vehicle.check_floor(x, y, f"--points item {item!r}")  # |y| <= width/2, finite
        chosen[f"({x:g},{y:g})"] = FloorPoint(f"({x:g},{y:g})", x, y)
    if not chosen:
        raise ValueError(f"--points = {text!r}: expected at least one point")
    return chosen


def _cmd_psd(args) -> int:
    import numpy as np

    from . import track
    from .response import output_psd, wheel_transfer
    from .ride import ride_grid

    if not 0 < args.f_min < args.f_max:
        raise ValueError(
            f"--f-min/--f-max = {args.f_min!r}/{args.f_max!r}: expected 0 < f_min < f_max Hz"
        )
    model = _build(args)
    points = _parse_points(args.points, args.points_file, model.vehicle)
    spectrum = track.by_name(args.spectrum)
    v = kmh_to_m_s(args.speed_kmh)
    track.check_coverage(spectrum, (args.f_min, args.f_max), [v], f"--spectrum {args.spectrum}")
    # refined at the poles, panels narrow enough for the wheelset delays at this speed (the r.m.s.
    # printed below is a quadrature over the grid)
    grid = ride_grid(model, args.f_min, args.f_max, v_min_m_s=v)
    if args.quantity == "vertical":
        rows = {k: model.body_vector(p.x_m, p.y_m) for k, p in points.items()}
        column = "psd_m2_s4_per_hz"
    else:
        rows = {k: model.roll_vector(p.x_m) for k, p in points.items()}
        column = "psd_rad2_s4_per_hz"
    wt = wheel_transfer(model, grid.f_hz, rows)
    import pandas as pd

    frames, rms = [], {}
    for coherence in args.coherence:
        psd = output_psd(wt, spectrum, v, coherence)
        for j, (name, p) in enumerate(points.items()):
            frames.append(
                pd.DataFrame(
                    {
                        "v_kmh": args.speed_kmh,
                        "coherence": coherence,
                        "body": "rigid" if model.is_rigid else "flexible",
                        "point": name,
                        "x_m": p.x_m,
                        "y_m": p.y_m,
                        "f_hz": grid.f_hz,
                        column: psd[:, j],
                    }
                )
            )
            rms[coherence, name] = float(np.sqrt(grid.integrate(psd[:, j])))
    table = pd.concat(frames, ignore_index=True)
    if args.out:
        write_csv_atomic(table, args.out)
        print(f"wrote {len(table)} rows to {args.out}")
    else:
        table.to_csv(sys.stdout, index=False, float_format="%.8g")
    unit = "m/s^2" if args.quantity == "vertical" else "rad/s^2"
    several = len(args.coherence) > 1
    for (coherence, name), r in rms.items():
        label = f"{coherence} {name}" if several else name
        print(
            f"# {label}: r.m.s. {r:.6g} ({unit}) over {args.f_min:g}-{args.f_max:g} Hz",
            file=sys.stderr,
        )
    return 0


def _cmd_sweep(args) -> int:
    import numpy as np

    from . import track
    from .ride import DEFINITIONS, ride_grid, ride_sweep

    speeds_kmh = args.speeds_kmh  # parsed by _parse_speeds_kmh (type=)
    if args.definition not in DEFINITIONS:
        raise ValueError(
            f"--definition = {args.definition!r}: expected one of {sorted(DEFINITIONS)}"
        )
    coherences = args.coherence  # parsed by _parse_coherences (type=)
    model = _build(args)
    points = _parse_points(args.points, args.points_file, model.vehicle)
    spectrum = track.by_name(args.spectrum)
    speeds = kmh_to_m_s(speeds_kmh)
    grid = ride_grid(model, v_min_m_s=float(speeds.min()))
    track.check_coverage(
        spectrum, (float(grid.f_hz[0]), float(grid.f_hz[-1])), speeds, f"--spectrum {args.spectrum}"
    )
    table = ride_sweep(model, grid, points, spectrum, speeds, coherences, args.definition)
    table.insert(0, "body", "rigid" if model.is_rigid else "flexible")
    table.insert(1, "spectrum", spectrum.name)
    table.insert(4, "x_m", table["point"].map({k: p.x_m for k, p in points.items()}))
    table.insert(5, "y_m", table["point"].map({k: p.y_m for k, p in points.items()}))
    if args.out:
        write_csv_atomic(table, args.out)
        print(f"wrote {len(table)} rows to {args.out}")
    else:
        table.to_csv(sys.stdout, index=False, float_format="%.8g")
    unit = DEFINITIONS[args.definition].unit
    for (coh, name), part in table.groupby(["coherence", "point"], sort=False):
        worst = part.iloc[int(np.argmax(part["index"].to_numpy()))]  # the first maximum
        print(
            f"# {coh} {name}: highest {args.definition} {worst['index']:.4g} {unit} at {worst['v_kmh']:.1f} km/h "
            f"({len(part)} speed{'s' if len(part) != 1 else ''}, grid {grid.size} frequencies)",
            file=sys.stderr,
        )
    return 0


def _simulate_run(args, model, points, spectrum, v, coherence):
    from . import simulate

    return simulate.run_track(
        model,
        spectrum,
        v,
        points,
        record_s=args.duration_s,
        track_m=None if args.track_km is None else 1000.0 * args.track_km,
        seed=args.seed,
        coherence=coherence,
        quantity=args.quantity,
        band_hz=(args.f_min, args.f_max),
        fs_min_hz=args.fs_min,
        method=args.method,
        start=args.start or "periodic",
        keep_profiles=bool(args.out_profile),
        progress=progress.printer("railride simulate", "samples"),
    )


def _cmd_simulate(args) -> int:
    import numpy as np

    from . import simulate, track

    if args.profile:  # a run over a given profile
        return cli_measured.simulate_over_profile(args, _build, _parse_points)
    if (args.track_km is None) == (args.duration_s is None):
        raise ValueError("--track-km / --duration-s: give exactly one of them")
    if len(args.coherence) != 1:
        raise ValueError(
            f"--coherence = {','.join(args.coherence)}: simulate draws one record, so it takes "
            "one coherence model (run it once per model)"
        )
    coherence = args.coherence[0]
    model = _build(args)
    points = _parse_points(args.points, args.points_file, model.vehicle)
    spectrum = track.by_name(args.spectrum)
    v = kmh_to_m_s(args.speed_kmh)
    try:
        run = _simulate_run(args, model, points, spectrum, v, coherence)
    except budget.ResourceError as exc:  # name the option the user typed, not run_track's
        flag, value = (
            ("--duration-s", args.duration_s)
            if args.track_km is None
            else ("--track-km", args.track_km)
        )
        raise budget.ResourceError(f"{flag} = {value:g}: {str(exc).split(': ', 1)[1]}") from None
    print(
        f"# {run.record_s:.6g} s of track ({run.record_s * v / 1000:.6g} km at {args.speed_kmh:g} "
        f"km/h), fs = {run.fs_hz:.6g} Hz, dx = {run.dx_m:.6g} m, {run.n_samples} samples x "
        f"{len(run.names)} point(s), {coherence} rails, seed {args.seed}",
        file=sys.stderr,
    )
    if args.out_profile:
        cli_measured.write_run_profile(run, args.out_profile)
    if args.out:
        simulate.write_run(run, args.out)
        print(f"wrote {run.n_samples * len(run.names)} rows to {args.out}")
    else:
        for chunk in simulate._csv_chunks(run, "%.10g"):
            sys.stdout.write(chunk.decode())
    if args.quantity != "vertical":
        return 0
    # the same indices from the frequency domain, side by side (0.002 Hz resolves every peak)
    from .response import output_psd, wheel_transfer

    f = np.linspace(args.f_min, args.f_max, round((args.f_max - args.f_min) / 0.002) + 1)
    rows = {k: model.body_vector(p.x_m, p.y_m) for k, p in points.items()}
    psd = output_psd(wheel_transfer(model, f, rows), spectrum, v, coherence)
    table = simulate.comfort_table(
        simulate.comfort_time(run), simulate.comfort_psd(f, psd, list(points), run.band_hz)
    )
    if args.summary:
        write_csv_atomic(table, args.summary)
    for name, part in table.groupby("point", sort=False):
        values: dict[str, tuple[float, float]] = {
            str(m): (float(t), float(f))
            for m, t, f in zip(part["metric"], part["time_domain"], part["frequency_domain"])
        }
        text = ", ".join(
            f"{label} {values[key][0]:.4g} ({values[key][1]:.4g})"
            for key, label in (
                ("wb_rms", "Wb r.m.s."),
                ("a_zp95", "a_zp95"),
                ("n_mvz", "N_MVZ"),
                ("sperling_wz", "Wz"),
            )
        )
        print(f"# {name}: {text}; time domain (frequency domain)", file=sys.stderr)
    return 0


def _cmd_map(args) -> int:
    from . import track
    from .floormap import check_half_width, floor_map, floor_response, map_estimate, worst_point
    from .ride import DEFINITIONS, ride_grid

    if args.points_file:  # parsed, but a map covers the whole floor: say so, not ignore it
        raise ValueError(
            f"--points-file = {args.points_file!r}: map uses no named points (it covers the "
            "whole floor); drop the option"
        )
    speeds_kmh = args.speeds_kmh
    model = _build(args)
    half = 0.5 * model.vehicle.width if args.half_width_m is None else args.half_width_m
    half = check_half_width(model, "--half-width-m", half)
    speeds = kmh_to_m_s(speeds_kmh)

    def check_size(n_nodes: int) -> None:
        rows, nbytes, seconds = map_estimate(
            model.vehicle.L, half, args.dx_m, args.dy_m, speeds.size, 1, n_nodes, worst=True
        )
        budget.check(
            f"--dx-m = {args.dx_m:g}, --dy-m = {args.dy_m:g}, --speeds-kmh: {speeds.size} speeds",
            nbytes,
            seconds,
            f"{rows:.4g} rows of the map",
        )

    check_size(0)  # the map alone, before the grid's eigen-analysis (the response adds time)
    grid = ride_grid(model, v_min_m_s=float(speeds.min()))
    check_size(grid.size)
    fr = floor_response(
        model, grid, track.by_name(args.spectrum), speeds, args.coherence, args.definition
    )
    worst = worst_point(
        fr, half, tol_m=args.tol_m, progress=progress.printer("railride map", "speeds")
    )
    table = floor_map(fr, half, args.dx_m, args.dy_m)
    if args.out:
        write_csv_atomic(table, args.out)
        print(f"wrote {len(table)} rows to {args.out}")
    else:
        table.to_csv(sys.stdout, index=False, float_format="%.8g")
    if args.worst_out:
        write_csv_atomic(worst, args.worst_out)
    n_points = len(table) // max(1, speeds.size)
    for _, w in worst.iterrows():
        print(
            f"# {w['coherence']} {w['v_kmh']:.1f} km/h: worst {args.definition} {w['index']:.4g} "
            f"{DEFINITIONS[args.definition].unit} at x = {w['x_m']:.2f} m, y = {w['y_m']:.2f} m "
            f"(to {args.tol_m:g} m; map of {n_points} points, |y| <= {half:g} m)",
            file=sys.stderr,
        )
    return 0


#: Unit of each ``chart --parameter``'s values, for the messages.
_VALUE_UNIT = {"bending1.f_hz": "Hz", "bending1.zeta": ""}


def _cmd_chart(args) -> int:
    speeds_kmh = args.speeds_kmh
    values = parse_range("--values", args.values, 0.0, math.inf, _VALUE_UNIT[args.parameter])
    from . import track  # after the cheap checks: charts and studies import pandas
    from .charts import design_chart, minimum_frequency
    from .studies import Evaluator

    model = _build(args)
    if args.tune:
        return _tune_chart(args, model, values)
    if model.n_tabulated:
        raise ValueError(
            f"chart --parameter {args.parameter}: the car body's modes are the tabulated set of "
            f"{model.vehicle.mode_set.source}, which has no analytic bending1; chart an "
            "equipment body with --tune NAME, or vary a mode with --set <mode>.f_hz=VALUE"
        )
    if model.is_rigid or model.n_bending < 1:
        why = (
            "drop --rigid"
            if args.rigid
            else "drop --n-bending 0"
            if args.n_bending == 0
            else "its modes file has none"
        )
        raise ValueError(f"chart: the car body needs its first bending mode ({why})")
    points = _parse_points(args.points, args.points_file, model.vehicle)
    base = Evaluator(
        model.vehicle,
        points,
        track.by_name(args.spectrum),
        kmh_to_m_s(speeds_kmh),
        args.coherence,
        args.definition,
    )
    try:
        chart = design_chart(
            base, args.parameter, values, progress=progress.printer("railride chart", "values")
        )
    except budget.ResourceError as exc:  # name the option the user typed
        raise budget.ResourceError(f"--values = {args.values!r}: {str(exc).split(': ', 1)[1]}")
    if args.out:
        write_csv_atomic(chart, args.out)
        print(f"wrote {len(chart)} rows to {args.out}")
    else:
        chart.to_csv(sys.stdout, index=False, float_format="%.8g")
    if args.parameter == "bending1.f_hz":
        minimum = minimum_frequency(chart, args.bound)
        if args.minimum_out:
            write_csv_atomic(minimum, args.minimum_out)
        ok = minimum[minimum["status"] != "not met"]
        print(
            f"# ratio <= {args.bound:g} at the worst point reachable at {len(ok)} of "
            f"{len(minimum)} speeds within {values[0]:g}-{values[-1]:g} Hz (free-free)",
            file=sys.stderr,
        )
        for _, r in ok.iterrows():
            print(
                f"# {r['v_kmh']:.1f} km/h: first bending >= {r['f_free_min_hz']:.3f} Hz free-free "
                f"({r['f_insitu_min_hz']:.3f} Hz in situ) [{r['status']}]",
                file=sys.stderr,
            )
    return 0


def _tune_chart(args, model, f_mount_hz) -> int:
    """``chart --tune NAME``: the absorber design chart of one equipment body."""
    from . import track
    from .absorber import ride_tuning_chart

    zetas = parse_range("--zetas", args.zetas, 0.0, math.inf, "", what="damping ratios")
    points = _parse_points(args.points, args.points_file, model.vehicle)
    chart = ride_tuning_chart(
        model.vehicle,
        args.tune,
        points,
        track.by_name(args.spectrum),
        kmh_to_m_s(args.speeds_kmh),
        f_mount_hz,
        zetas,
        args.coherence,
        args.definition,
    )
    if args.out:
        write_csv_atomic(chart, args.out)
        print(f"wrote {len(chart)} rows to {args.out}")
    else:
        chart.to_csv(sys.stdout, index=False, float_format="%.8g")
    best = chart[chart["optimum"]].iloc[0]
    print(
        f"# {args.tune}: best mounts {best['f_mount_hz']:g} Hz, zeta {best['zeta_mount']:g} "
        f"(k = {best['k_n_m']:.4g} N/m, c = {best['c_ns_m']:.4g} N s/m): worst index "
        f"{best['value']:.4g}",
        file=sys.stderr,
    )
    return 0


def _cmd_data(args) -> int:
    from .datafiles import data_dir, data_path

    print(data_path(args.relative) if args.relative else data_dir())
    return 0


def _cmd_explore(args) -> int:
    from .explore import serve
    from .parameters import load_points, load_vehicle

    _default_vehicle(args)
    vehicle = load_vehicle(args.vehicle, args.modes, equipment=args.equipment)
    points_csv = Path(args.vehicle).with_name(Path(args.vehicle).stem + "_points.csv")
    points = load_points(points_csv, vehicle) if points_csv.is_file() else {}

    def ready(url: str) -> None:
        print(f"railride explore: serving {vehicle.source} at {url} (Ctrl+C to stop)", flush=True)

    try:
        serve(
            vehicle,
            points,
            host=args.host,
            port=args.port,
            show=args.show,
            on_ready=ready,
            blas_threads=args.blas_threads or None,
        )
    except KeyboardInterrupt:
        pass
    return 0


#: Every command: name, one-line help, the function adding its options, the function running it.
_COMMANDS = (
    (
        "modes",
        "natural frequencies, damping ratios and names of the modes",
        _modes_options,
        _cmd_modes,
    ),
    ("psd", "acceleration PSD at floor points for one speed and track", _psd_options, _cmd_psd),
    ("sweep", "ride index at floor points against speed (Figs. 12-15)", _sweep_options, _cmd_sweep),
    (
        "simulate",
        "time-domain run over a random track: floor accelerations, EN 12299",
        _simulate_options,
        _cmd_simulate,
    ),
    ("map", "ride index over the whole floor and its worst point", _map_options, _cmd_map),
    (
        "chart",
        "design chart: ride index and flexible/rigid ratio over a mode parameter x speed",
        _chart_options,
        _cmd_chart,
    ),
    (
        "explore",
        "interactive explorer in the browser (a local web app)",
        _explore_options,
        _cmd_explore,
    ),
    ("data", "path of the data files railride ships (vehicles, spectra)", _data_options, _cmd_data),
    (
        "comfort",
        "EN 12299 / ISO 2631-1 evaluation of a measured ride record",
        lambda p: cli_measured.comfort_options(p, _out_arg),
        cli_measured.run_comfort,
    ),
    (
        "track",
        "track spectrum estimated from a measured rail-level profile",
        lambda p: cli_measured.track_options(p, _out_arg, _number),
        cli_measured.run_track_estimate,
    ),
)

#: The top-level help's description (plain text: the module docstring is reStructuredText).
_DESCRIPTION = textwrap.fill(
    "railride: ride comfort of a railway car with a flexible car body, in the frequency "
    "domain (track spectra, rail coherence, EN 12299 ride indices). Every command writes CSV; "
    "'railride <command> --help' shows its options, defaults and examples.",
    width=78,
)


def build_parser() -> argparse.ArgumentParser:
    """The ``railride`` argument parser: every command, its options, defaults and examples.

    Returns
    -------
    argparse.ArgumentParser
    """
    parser = _Parser(prog="railride", description=_DESCRIPTION, formatter_class=_Help)
    parser.add_argument("--version", action="version", version=f"railride {__version__}")
    parser.add_argument(
        "--max-memory-gb",
        type=_number("--max-memory-gb", 0.0, 1e6, "GB"),
        help=f"refuse a computation estimated above this memory, GB (default "
        f"{budget.MAX_MEMORY_GB:g}, or RAILRIDE_MAX_MEMORY_GB)",
    )
    parser.add_argument(
        "--max-minutes",
        type=_number("--max-minutes", 0.0, 1e6, "min"),
        help=f"refuse a computation estimated above this time, min (default "
        f"{budget.MAX_MINUTES:g}, or RAILRIDE_MAX_MINUTES)",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="command")
    for name, help_text, add_options, run in _COMMANDS:
        p = _add_command(sub, name, help_text)
        add_options(p)
        p.set_defaults(func=run)
    return parser


#: Input-file options (dests): an output option naming the same file would overwrite it.
INPUT_DESTS = ("record", "profile", "vehicle", "modes", "equipment", "points_file", "spectrum")
#: Figure formats ``save_figure`` writes (matplotlib's, without importing it).
FIGURE_SUFFIXES: tuple[str, ...] = (".png", ".pdf", ".svg", ".svgz", ".eps", ".ps", ".jpg")
FIGURE_SUFFIXES += (".jpeg", ".tif", ".tiff", ".webp", ".gif", ".avif", ".pgf", ".raw", ".rgba")


def _check_outputs(args) -> None:
    """Every output-path option (dest ``out``, ``csv``, ``out_*``) checked before computing:
    writable, not one of the inputs nor another output, a figure's format known."""
    options = vars(args)
    seen: dict[str, str] = {}
    for dest in INPUT_DESTS:
        value = options.get(dest)
        if isinstance(value, (str, Path)) and Path(value).is_file():
            seen[os.path.realpath(value)] = dest
    for dest, value in options.items():
        if (dest in OUTPUT_DESTS or dest.startswith("out_")) and isinstance(value, (str, Path)):
            io.check_target(value)
            flag = "--" + dest.replace("_", "-")
            real = os.path.realpath(value)
            if real in seen:
                other = "--" + seen[real].replace("_", "-")
                why = (
                    "writing it would replace that input"
                    if seen[real] in INPUT_DESTS
                    else "both would write it"
                )
                raise io.OutputError(
                    f"{flag} {str(value)!r}: the same file as {other}: {why}; give another "
                    "file name"
                )
            seen[real] = dest
            if "figure" in dest and Path(value).suffix.lower() not in FIGURE_SUFFIXES:
                raise io.OutputError(
                    f"{flag} {str(value)!r}: unknown figure format "
                    f"{Path(value).suffix or '(no suffix)'!r}; expected one of "
                    f"{', '.join(FIGURE_SUFFIXES)}"
                )


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def main(argv: list[str] | None = None) -> int:
    """Run one command.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after ``railride`` (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 on success, 2 on bad input (one line on stderr), 130 on Ctrl-C, 143 on
        SIGTERM, 141 on a closed output pipe.
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2), already printed on one line
        return exc.code if isinstance(exc.code, int) else 2
    command = args.command
    io.raise_on_sigterm()  # SIGTERM, like Ctrl-C, removes the temporary file being written
    try:
        _check_outputs(args)
        _default_vehicle(args)
        if command in ("psd", "sweep", "simulate", "chart") and not args.points_file:
            default = Path(args.vehicle).with_name(Path(args.vehicle).stem + "_points.csv")
            args.points_file = str(default) if default.is_file() else None
        with budget.limits(args.max_memory_gb, args.max_minutes):
            return args.func(args)
    except KeyboardInterrupt:
        print(f"railride {command}: interrupted", file=sys.stderr)
        return 130
    except io.Terminated:
        print(f"railride {command}: terminated", file=sys.stderr)
        return 143
    except BrokenPipeError:  # e.g. `railride sweep ... | head`: stop quietly
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 (no flush error at exit)
        except OSError:
            pass
        return 141
    except (ParameterError, ValueError, TypeError, OSError, ImportError) as exc:
        if os.environ.get("RAILRIDE_TRACEBACK"):
            raise
        print(f"railride {command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
