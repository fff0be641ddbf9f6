"""The design commands ``railride map`` and ``railride chart``: thin handlers over
:mod:`railride.floormap`, :mod:`railride.charts` and :mod:`railride.absorber` (kept out of
:mod:`railride.cli`, which holds their parser entries, so that each module stays small).
"""

from __future__ import annotations

import math
import sys

from . import budget, progress
from ._checks import parse_range

__all__ = ["cmd_chart", "cmd_map"]


def cmd_map(args) -> int:
    """``railride map``: the ride index over the floor and its worst point."""
    from . import track
    from .cli import _build, write_csv_atomic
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
    speeds = speeds_kmh / 3.6
    grid = ride_grid(model, v_min_m_s=float(speeds.min()))
    rows, nbytes, seconds = map_estimate(
        model.vehicle.L, half, args.dx_m, args.dy_m, speeds.size, 1, grid.size, worst=True
    )
    budget.check(
        f"--dx-m = {args.dx_m:g}, --dy-m = {args.dy_m:g}, --speeds-kmh: {speeds.size} speeds",
        nbytes,
        seconds,
        f"{rows:.4g} rows of the map",
    )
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


def cmd_chart(args) -> int:
    """``railride chart``: the design chart of a parameter (or ``--tune``: an absorber)."""
    from . import track
    from .charts import design_chart, minimum_frequency
    from .cli import _build, _parse_points, write_csv_atomic
    from .studies import Evaluator

    speeds_kmh = args.speeds_kmh
    values = parse_range("--values", args.values, 0.0, math.inf, _VALUE_UNIT[args.parameter])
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
        speeds_kmh / 3.6,
        (args.coherence,),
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
    from .cli import _parse_points, write_csv_atomic

    zetas = parse_range("--zetas", args.zetas, 0.0, math.inf, "", what="damping ratios")
    points = _parse_points(args.points, args.points_file, model.vehicle)
    chart = ride_tuning_chart(
        model.vehicle,
        args.tune,
        points,
        track.by_name(args.spectrum),
        args.speeds_kmh / 3.6,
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
