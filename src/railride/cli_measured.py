"""The commands on measured data, ``railride comfort --record``, ``railride track --profile``
and ``railride simulate --profile``: parser entries and thin handlers over
:mod:`railride.records`, :mod:`railride.profile` and :mod:`railride.simulate_profile` (kept out
of :mod:`railride.cli` so that each module stays small).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .model import Model
    from .simulate import TrackRun

__all__ = [
    "add_simulate_profile_args",
    "comfort_options",
    "run_comfort",
    "run_track_estimate",
    "simulate_over_profile",
    "track_options",
]

_EPILOG = {
    "comfort": """examples:
  railride comfort --record ride.csv.gz --out comfort.csv
  railride comfort --record ride.csv --out comfort.csv --out-blocks blocks.csv --out-figure ride.png
  railride comfort --record run.csv.gz --periodic --out comfort.csv   # a record of railride simulate

The record: t_s (s, uniform) and any of accel_x_m_s2, accel_y_m_s2, accel_z_m_s2 (m/s^2;
accel_m_s2, simulate's column, is read as z), optionally a point column. Output: point,
quantity, value, unit (N_MV, a_XP95 ..., Cc_*_max, Wz_y, Wz_z, a_w, VDV_z, crest_factor_z).
""",
    "track": """examples:
  railride track --profile rails.csv --out spectrum.csv --out-figure spectrum.png
  railride sweep --vehicle data/vehicles/shinkansen100.csv --spectrum spectrum.csv --speeds-kmh 200,300

The profile: x_m (m, uniform) and z_right_m, z_left_m (m). The spectrum CSV (Welch estimate,
95 % band, FRA fit) is a --spectrum file of every command for the n it covers.
""",
}


def _read_as_option(read: Callable, path: str, flag: str):
    """``read(path)``, its errors naming the option: ``record 'x.csv': ...`` becomes
    ``--record 'x.csv': ...`` (same type, one line)."""
    try:
        return read(path)
    except ValueError as exc:
        text = str(exc)
        word = flag.lstrip("-")
        if not text.startswith(word + " "):
            raise
        raise type(exc)(f"--{text}") from None


def _stem_path(path: str, suffix: str) -> Path:
    p = Path(path)
    return p.with_name(p.stem + suffix)


def run_comfort(args: argparse.Namespace) -> int:
    """``railride comfort --record``: the record's indices, blocks and figures.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    int
        Exit status 0.
    """
    from . import progress, records
    from .cli import write_csv_atomic
    from .io import save_figure

    evaluations = _read_as_option(
        lambda path: records.evaluate_file(
            path, args.variant, args.periodic, progress.printer("railride comfort", "points")
        ),
        args.record,
        "--record",
    )
    table = records.summary_table(evaluations)
    if args.out:
        write_csv_atomic(table, args.out)
        print(f"wrote {len(table)} rows to {args.out}")
    else:
        table.to_csv(sys.stdout, index=False, float_format="%.8g")
    if args.out_blocks:
        write_csv_atomic(records.blocks_table(evaluations), args.out_blocks)
    if args.out_figure:
        for e in evaluations:
            fig_path = Path(args.out_figure)
            if len(evaluations) > 1:
                fig_path = _stem_path(args.out_figure, f"_{e.point}{fig_path.suffix}")
            save_figure(records.record_figure(e), [fig_path])
            write_csv_atomic(e.cc, _stem_path(str(fig_path), "_cc.csv"))
            write_csv_atomic(e.psd, _stem_path(str(fig_path), "_psd.csv"))
    for e in evaluations:
        v = e.values
        main = "N_MV" if "N_MV" in v else next(k for k in ("N_MVZ", "N_MVY", "N_MVX") if k in v)
        print(
            f"# {e.point or 'record'}: {main} {v[main][0]:.4g}, "
            + ", ".join(
                f"{k} {v[k][0]:.4g}" for k in ("a_XP95", "a_YP95", "a_ZP95", "a_w") if k in v
            )
            + f" ({int(v['n_blocks'][0])} blocks of 5 s at {v['fs_hz'][0]:.6g} Hz)",
            file=sys.stderr,
        )
    return 0


def run_track_estimate(args: argparse.Namespace) -> int:
    """``railride track --profile``: the profile's spectrum and FRA fit.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.

    Returns
    -------
    int
        Exit status 0.

    Raises
    ------
    ValueError
        For a ``--segment-m`` the profile cannot hold (the message names the option).
    """
    from . import profile
    from .cli import write_csv_atomic
    from .io import save_figure

    prof = _read_as_option(profile.read_profile, args.profile, "--profile")
    try:
        est = profile.estimate(prof, args.segment_m)
    except ValueError as exc:  # name the option the user typed
        text = str(exc)
        if not text.startswith("segment_m = "):
            raise
        raise type(exc)("--segment-m = " + text.split(" = ", 1)[1]) from None
    fit = profile.fit_fra(est)
    table = profile.spectrum_table(est, fit)
    write_csv_atomic(table, args.out)
    print(f"wrote {len(table)} rows to {args.out}")
    if args.out_fit:
        import pandas as pd

        rows = [(k, fit.params[k], fit.stderr[k]) for k in fit.params]
        write_csv_atomic(pd.DataFrame(rows, columns=["parameter", "value", "stderr"]), args.out_fit)
    if args.out_figure:
        save_figure(profile.profile_figure(table, fit), [args.out_figure])
        write_csv_atomic(table, _stem_path(args.out_figure, ".csv"))
    p = fit.params
    print(
        f"# {prof.length_m / 1000:.6g} km at {prof.dx_m:g} m, {est.n_segments} segments of "
        f"{est.segment_m:g} m (dof {est.dof:.0f}); FRA fit: Av {p['Av_m2_cyc_per_m']:.4g}, "
        f"Ac {p['Ac_m2_cyc_per_m']:.4g} m^2 cycle/m; closest FRA class {fit.closest_class}",
        file=sys.stderr,
    )
    return 0


def comfort_options(p: argparse.ArgumentParser, out_arg: Callable[..., None]) -> None:
    """The options of ``railride comfort`` (a row of :data:`railride.cli._COMMANDS`).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``comfort`` parser.
    out_arg : callable
        :mod:`railride.cli`'s output-option helper.
    """
    p.epilog = _EPILOG["comfort"]
    p.add_argument("--record", required=True, help="record CSV (.csv.gz: gzip)")
    p.add_argument(
        "--variant",
        default="en12299",
        choices=("en12299", "iso8041"),
        help="Wb constants of the EN 12299 indices",
    )
    p.add_argument(
        "--periodic",
        action="store_true",
        help="the record is one period of a periodic signal (railride simulate's records)",
    )
    out_arg(p, help_text="CSV of the indices, point,quantity,value,unit (default: stdout)")
    out_arg(p, "--out-blocks", "CSV of the 5 s block r.m.s. values per point")
    out_arg(p, "--out-figure", "figure of Cc(t) and the PSD (.png/.pdf; data as _cc/_psd CSVs)")


def track_options(
    p: argparse.ArgumentParser,
    out_arg: Callable[..., None],
    number: Callable[..., Callable[[str], float]],
) -> None:
    """The options of ``railride track`` (a row of :data:`railride.cli._COMMANDS`).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``track`` parser.
    out_arg, number : callable
        :mod:`railride.cli`'s helpers (an output option, a bounded number).
    """
    p.epilog = _EPILOG["track"]
    p.add_argument("--profile", required=True, help="profile CSV: x_m, z_right_m, z_left_m (m)")
    p.add_argument(
        "--segment-m",
        type=number("--segment-m", 0.0, 1e5, "m"),
        default=1024.0,
        help="Welch segment length, m",
    )
    out_arg(p, help_text="spectrum CSV to write (a --spectrum file)", required=True)
    out_arg(p, "--out-fit", "CSV of the fitted FRA parameters and their standard errors")
    out_arg(p, "--out-figure", "figure of the estimate, band, fit and FRA classes (.png/.pdf)")


def add_simulate_profile_args(p: argparse.ArgumentParser, out_arg: Callable[..., None]) -> None:
    """Add ``--profile`` and ``--out-profile`` to ``railride simulate``.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The ``simulate`` parser.
    out_arg : callable
        :mod:`railride.cli`'s output-option helper.
    """
    p.add_argument(
        "--profile",
        help="run over this rail-level profile CSV (x_m, z_right_m, z_left_m in m) instead of "
        "a synthesised track; --start rest by default; --spectrum, --coherence, --seed, "
        "--method and the band are not used",
    )
    out_arg(
        p,
        "--out-profile",
        "write the synthesised rails (pre-emphasised samples, x_m, z_right_m, z_left_m) as a "
        "--profile file",
    )


def write_run_profile(run: TrackRun, path: str) -> None:
    """The rails of a synthesised run as a ``--profile`` file (17 significant digits)."""
    from .profile import write_profile
    from .simulate_profile import profile_of_run

    write_profile(profile_of_run(run), path, float_format="%.17g")
    print(f"wrote the run's profile to {path}", file=sys.stderr)


def simulate_over_profile(
    args: argparse.Namespace,
    build: Callable[[argparse.Namespace], Model],
    parse_points: Callable[..., dict],
) -> int:
    """``railride simulate --profile``: the run over the profile, its record and its indices.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed ``simulate`` options.
    build, parse_points : callable
        :mod:`railride.cli`'s model builder and point parser.

    Returns
    -------
    int
        Exit status 0.

    Raises
    ------
    ValueError
        For --track-km, --duration-s or --out-profile given with --profile (the record covers
        the profile, which is the input).
    """
    from . import budget, progress, records, simulate
    from .cli import write_csv_atomic
    from .profile import read_profile
    from .simulate_profile import check_profile_file_run, run_profile
    from .units import kmh_to_m_s

    if args.track_km is not None or args.duration_s is not None:
        raise ValueError(
            "--profile with --track-km / --duration-s: the record covers the whole profile "
            "(cut the profile file to run over a part of it)"
        )
    if args.out_profile:
        raise ValueError(
            f"--profile with --out-profile {args.out_profile!r}: the profile is the input "
            f"({args.profile!r}); --out-profile writes the rails of a synthesised run"
        )
    model = build(args)
    points = parse_points(args.points, args.points_file, model.vehicle)
    v = kmh_to_m_s(args.speed_kmh)
    try:
        # the run's size from the file's size, before the file is read
        check_profile_file_run(model, args.profile, v, len(points), args.fs_min)
        prof = _read_as_option(read_profile, args.profile, "--profile")
        run = run_profile(
            model,
            prof,
            v,
            points,
            quantity=args.quantity,
            fs_min_hz=args.fs_min,
            start=args.start or "rest",
            progress=progress.printer("railride simulate", "samples"),
        )
    except budget.ResourceError as exc:  # name the options the user typed
        text = str(exc)
        for head in (
            f"--profile {args.profile!r}: ",
            f"profile {str(Path(args.profile))!r} at v_m_s = ",
            f"profile {args.profile} at v_m_s = ",
        ):
            if text.startswith(head):
                text = text[len(head) :]
                text = text.split(": ", 1)[1] if head.endswith("= ") else text
                break
        raise budget.ResourceError(
            f"--profile {args.profile!r} at --speed-kmh {args.speed_kmh:g}: {text}"
        ) from None
    except ValueError as exc:  # "profile <file>: too short ..." names the option
        text = str(exc)
        if not text.startswith("profile "):
            raise
        raise type(exc)(f"--profile {args.profile!r}: {text.split(': ', 1)[1]}") from None
    print(
        f"# profile {args.profile}: {prof.length_m / 1000:.6g} km at {prof.dx_m:g} m, "
        f"{args.speed_kmh:g} km/h, fs = {run.fs_hz:.6g} Hz, {run.n_samples} samples x "
        f"{len(run.names)} point(s) ({run.record_s:.6g} s, start {run.start}, "
        f"{run.discarded_s:.3g} s of start-up discarded)",
        file=sys.stderr,
    )
    if args.out:
        simulate.write_run(run, args.out)
        print(f"wrote {run.n_samples * len(run.names)} rows to {args.out}")
    else:
        for chunk in simulate._csv_chunks(run, "%.10g"):
            sys.stdout.write(chunk.decode())
    if args.quantity != "vertical":
        return 0
    evaluations = [
        records.evaluate(
            records.Record(name, 0.0, run.fs_hz, {"z": run.values[:, k]}),
            periodic=run.start == "periodic",
        )
        for k, name in enumerate(run.names)
    ]
    if args.summary:
        write_csv_atomic(records.summary_table(evaluations), args.summary)
    for e in evaluations:
        v_ = e.values
        print(
            f"# {e.point}: N_MVZ {v_['N_MVZ'][0]:.4g}, a_ZP95 {v_['a_ZP95'][0]:.4g} m/s^2, "
            f"Cc_z_max {v_['Cc_z_max'][0]:.4g} m/s^2, Wz_z {v_['Wz_z'][0]:.4g}",
            file=sys.stderr,
        )
    return 0
