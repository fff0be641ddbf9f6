"""The ``railride`` command line's options: the parser and help classes, typed argument
converters, the options every command shares and each command's option set, the commands'
examples (epilogs). :mod:`railride.cli` holds the commands, their table and ``main``; this
module holds nothing that computes.
"""

from __future__ import annotations

import argparse
import math
import re

from . import cli_measured, io
from ._checks import MAX_SPEED_KMH, MAX_SPEEDS, check_choice, parse_speeds_kmh, range_text

#: Highest frequency a command may ask for, Hz (grids grow with the band).
MAX_F_HZ = 1000.0


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line (``railride psd: error: ...``), exit status 2.

    A value starting with ``-`` and a digit (``--points '-1,0'``, a point at x = -1 m) is a
    value, not an option: argparse's own test knows only plain negative numbers, and said
    "expected one argument" (no option of railride starts with a digit).
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-\.?\d")

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


class _Help(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Defaults shown (where there is one), epilogs printed as written."""

    def _get_help_string(self, action):
        if action.default in (None, False, []) or "%(default)" in (action.help or ""):
            return action.help
        return super()._get_help_string(action)


def _argtype(convert, label: str):
    """An argparse ``type=`` from a function raising ValueError/TypeError/OSError with a message."""

    def parse(text: str):
        try:
            return convert(text)
        except (ValueError, TypeError, OSError) as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = label
    return parse


def _number(flag: str, lo: float, hi: float, unit: str, open_lo: bool = True):
    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = None
        if value is None or not (
            math.isfinite(value) and (lo < value if open_lo else lo <= value) and value <= hi
        ):
            rng = range_text("value", lo, hi, unit, open_lo=open_lo)
            raise ValueError(f"{flag} = {text}: expected a finite number, {rng}")
        return value

    return _argtype(convert, flag)


def _count(flag: str):
    def convert(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise ValueError(f"{flag} = {text}: expected a whole number >= 0") from None
        if value < 0:
            raise ValueError(f"{flag} = {text}: expected a whole number >= 0")
        return value

    return _argtype(convert, flag)


def _output(flag: str):
    def convert(text: str) -> str:
        io.check_target(text)
        return text

    return _argtype(convert, flag)


#: ``--vehicle``: the shipped car unless another file is named.
_VEHICLE_HELP = (
    "vehicle parameter CSV (default: the packaged Shinkansen series-100 car, "
    "'railride data vehicles/shinkansen100.csv')"
)


def _model_args(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--vehicle", help=_VEHICLE_HELP)
    parser.add_argument(
        "--modes",
        help="flexible-mode CSV (kind,order,f_hz,zeta), or a tabulated mode set: FE or measured "
        "shapes as UFF (.unv/.uff) or the mode-set CSV (docs/modesets.md); default: <vehicle "
        "stem>_modes.csv beside the vehicle file, which must exist unless --rigid",
    )
    parser.add_argument(
        "--equipment",
        help="under-floor equipment CSV (name,x_m,y_m,mass_kg,k_n_m,c_ns_m): bodies hung on "
        "mounts under the car body",
    )
    parser.add_argument(
        "--rigid",
        action="store_true",
        help="rigid car body (no flexible modes; no modes file needed)",
    )
    parser.add_argument(
        "--n-bending",
        type=_count("--n-bending"),
        help="number of bending modes to use (default: all listed in the modes file)",
    )
    parser.add_argument(
        "--n-torsion",
        type=_count("--n-torsion"),
        help="number of torsion modes to use (default: all listed in the modes file)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="change a parameter for this run, SI units (repeatable): a vehicle symbol, "
        "e.g. ks=1.5e6, or a mode field, e.g. bending1.f_hz=9.22",
    )
    parser.add_argument(
        "--allow-implausible",
        action="store_true",
        help="skip the plausibility ranges of the parameters (railride.parameters."
        "PARAMETER_SPEC) for an unusual study, e.g. a scaled rig model; physical limits "
        "still apply and the model's modes are checked",
    )


def _parse_speeds_kmh(text: str):
    """Speeds from "90:396:2" (first:last:step, km/h) or "180,270,300" (the one parser,
    :func:`railride._checks.parse_speeds_kmh`)."""
    return parse_speeds_kmh(text, "--speeds-kmh")


def _parse_coherences(text: str) -> tuple[str, ...]:
    """Coherence models from "all" or "partial,correlated" (names of track.COHERENCE_MODELS)."""
    from . import track

    if text.strip() == "all":
        return track.COHERENCE_MODELS
    coherences = tuple(c.strip() for c in text.split(",") if c.strip())
    unknown = [c for c in coherences if c not in track.COHERENCE_MODELS]
    if unknown or not coherences:
        raise ValueError(
            f"--coherence = {text!r}: expected 'all' or comma-separated names from "
            f"{', '.join(track.COHERENCE_MODELS)}"
        )
    return coherences


_EPILOG = {
    "modes": """examples:
  railride modes                                  # the packaged series-100 car
  railride modes --vehicle mycar.csv --rigid      # your car (railride data: a copy to edit)
  railride modes --set bending1.f_hz=9.22 --out modes.csv
""",
    "psd": """examples:
  railride psd --speed-kmh 300 --points "A;F;20.0,1.2" --out psd.csv
  railride psd --quantity roll --coherence correlated --points C
  railride psd --spectrum data/track/example_user_spectrum.csv

Points are names from the points file or x,y in m (0 <= x <= L, |y| <= width/2 of the car).
""",
    "sweep": """examples:
  railride sweep --speeds-kmh 90:396:1 --points "E;F" --out sweep.csv
  railride sweep --coherence partial,correlated --definition band_rms_4_20
  railride sweep --set ks=1.5e6 --points F --speeds-kmh 180,270,300

A spectrum CSV must cover n = f/v for the 0.1-100 Hz ride band at every speed
(data/track/example_user_spectrum.csv, 1e-4 to 20 cycle/m, serves 18-3600 km/h).
""",
    "data": """examples:
  railride data                                  # the folder (vehicles/, track/, targets/, ...)
  railride data vehicles/shinkansen100.csv       # one file, e.g. as a --vehicle argument
  cp "$(railride data vehicles/shinkansen100.csv)" mycar.csv   # a copy to edit

The files' provenance: data/README.md in the folder.
""",
    "simulate": """examples:
  railride simulate --speed-kmh 300 --track-km 20 --seed 1 --points "A;F" --out run.csv.gz
  railride simulate --duration-s 600 --summary indices.csv --out run.csv.gz
  railride simulate --quantity roll --points C --duration-s 120 --out roll.csv
  railride simulate --speed-kmh 300 --profile rails.csv.gz --points C --summary indices.csv --out run.csv.gz

The record is one period of a periodic rail profile (steady state from its first sample); the
EN 12299 indices of the record and their frequency-domain estimates go to stderr.
""",
}


def _spectrum_help() -> str:
    from .track import SPECTRUM_NAMES

    return f"track spectrum: one of {', '.join(SPECTRUM_NAMES)}, or a CSV path (railride.track.from_csv)"


def _add_command(sub, name: str, help_text: str):
    return sub.add_parser(
        name, help=help_text, description=help_text, epilog=_EPILOG.get(name), formatter_class=_Help
    )


# ---------------------------------------------------------------------------- shared options
def _spectrum_arg(p) -> None:
    p.add_argument("--spectrum", default="fra6", help=_spectrum_help())


def _coherence_arg(p, default: str, one_record: bool = False) -> None:
    """``--coherence``, the same syntax in every command: 'all' or a comma-separated list."""
    from .track import COHERENCE_MODELS

    names = ", ".join(COHERENCE_MODELS)
    extra = " (one record: a single model)" if one_record else ""
    p.add_argument(
        "--coherence",
        type=_argtype(_parse_coherences, "--coherence"),
        default=default,
        help=f"rail coherence model(s){extra}: 'all' or comma-separated names from {names}",
    )


def _speed_arg(p) -> None:
    p.add_argument(
        "--speed-kmh",
        type=_number("--speed-kmh", 0.0, MAX_SPEED_KMH, "km/h"),
        default=300.0,
        help=f"train speed, km/h (0 < v <= {MAX_SPEED_KMH:g})",
    )


def _speeds_arg(p, default: str) -> None:
    p.add_argument(
        "--speeds-kmh",
        type=_argtype(_parse_speeds_kmh, "--speeds-kmh"),
        default=default,
        help=f"'first:last:step' (last included when on the step) or a comma-separated list, "
        f"km/h; at most {MAX_SPEEDS} speeds, 0 < v <= {MAX_SPEED_KMH:g}",
    )


def _points_args(p, help_text: str = "';'-separated point names or x,y pairs in m") -> None:
    p.add_argument("--points", default="A;B;C;D;E;F", help=help_text)
    p.add_argument("--points-file", help="named floor points CSV (default: <vehicle>_points.csv)")


def _quantity_arg(p) -> None:
    p.add_argument(
        "--quantity",
        default="vertical",
        choices=("vertical", "roll"),
        help="vertical acceleration (m/s^2) or roll acceleration (rad/s^2): vertical, roll",
    )


def _band_args(p, f_min: float, f_max: float, what: str = "frequency") -> None:
    p.add_argument(
        "--f-min",
        type=_number("--f-min", 0.0, MAX_F_HZ, "Hz"),
        default=f_min,
        help=f"lowest {what}, Hz",
    )
    p.add_argument(
        "--f-max",
        type=_number("--f-max", 0.0, MAX_F_HZ, "Hz"),
        default=f_max,
        help=f"highest {what}, Hz (<= {MAX_F_HZ:g})",
    )


#: The keys of :data:`railride.ride.DEFINITIONS`, sorted (a test checks they agree): the
#: parser names them without importing railride.ride, whose scipy/pandas imports took ~0.9 s
#: of every command's start, refusals included.
DEFINITION_NAMES = (
    "band_ms_4_20",
    "band_rms_4_20",
    "nmvz",
    "wb_rms",
    "wb_rms_4_20",
    "wb_rms_full",
    "wb_rms_iso",
)


def _definition_arg(p) -> None:
    p.add_argument(
        "--definition",
        default="wb_rms",
        type=_argtype(lambda t: check_choice("--definition", t, DEFINITION_NAMES), "--definition"),
        help=f"ride index (railride.ride.DEFINITIONS): {', '.join(DEFINITION_NAMES)}; "
        "wb_rms is the paper's",
    )


def _out_arg(
    p,
    flag: str = "--out",
    help_text: str = "CSV file to write (default: standard output)",
    required: bool = False,
):
    p.add_argument(flag, type=_output(flag), help=help_text, required=required)


def _modes_options(p) -> None:
    _model_args(p)
    _out_arg(p, help_text="also write the table to this CSV file")
    # the name before 0.2.0, kept so that scripts keep working (hidden from the help)
    p.add_argument("--csv", dest="out", type=_output("--csv"), help=argparse.SUPPRESS)


def _psd_options(p) -> None:
    _model_args(p)
    _spectrum_arg(p)
    _coherence_arg(p, "partial")
    _speed_arg(p)
    _points_args(p, "';'-separated point names or x,y pairs in m, e.g. 'A;F;20.0,1.2'")
    _quantity_arg(p)
    _band_args(p, 0.1, 40.0)
    _out_arg(p)


def _sweep_options(p) -> None:
    _model_args(p)
    _spectrum_arg(p)
    _coherence_arg(p, "all")
    _speeds_arg(p, "90:396:1")
    _points_args(p)
    _definition_arg(p)
    _out_arg(p)


def _simulate_options(p) -> None:
    _model_args(p)
    _spectrum_arg(p)
    _coherence_arg(p, "partial", one_record=True)
    _speed_arg(p)
    p.add_argument(
        "--track-km",
        type=_number("--track-km", 0.0, 1e5, "km"),
        help="track length, km (one period of the record); or --duration-s",
    )
    p.add_argument(
        "--duration-s",
        type=_number("--duration-s", 0.0, 1e6, "s"),
        help="record length, s (instead of --track-km)",
    )
    p.add_argument("--seed", type=_count("--seed"), default=1, help="seed of the track synthesis")
    _points_args(p)
    _quantity_arg(p)
    _band_args(p, 0.4, 100.0, "track frequency")
    p.add_argument(
        "--fs-min",
        type=_number("--fs-min", 0.0, 1e5, "Hz"),
        help="lowest sample rate, Hz (default 4 f_max)",
    )
    p.add_argument(
        "--method",
        default="random_phase",
        choices=("random_phase", "gaussian"),
        help="track synthesis: random_phase (fixed amplitudes) or gaussian",
    )
    p.add_argument(
        "--start",
        choices=("periodic", "rest"),
        help="periodic (steady state from the first sample; the default) or rest (transient "
        "discarded; the default with --profile)",
    )
    _out_arg(p, help_text="CSV file (.csv.gz: gzip) to write (default: standard output)")
    _out_arg(p, "--summary", "CSV of the EN 12299 indices, time vs frequency domain")
    cli_measured.add_simulate_profile_args(p, _out_arg)  # --profile, --out-profile


def _map_options(p) -> None:
    _model_args(p)
    _spectrum_arg(p)
    _coherence_arg(p, "partial")
    _speeds_arg(p, "300")
    p.add_argument(
        "--half-width-m",
        type=_number("--half-width-m", 0.0, 10.0, "m"),
        help="floor half-width mapped, m (default: half the vehicle's width row)",
    )
    for flag, hi, default, what in (
        ("--dx-m", 25.0, 0.25, "map step along the car, m"),
        ("--dy-m", 5.0, 0.1, "map step across the car, m"),
        ("--tol-m", 1.0, 0.01, "the worst point is located to this, m"),
    ):
        p.add_argument(flag, type=_number(flag, 0.0, hi, "m"), default=default, help=what)
    p.add_argument("--points-file", help="named floor points CSV (default: <vehicle>_points.csv)")
    _definition_arg(p)
    _out_arg(p, help_text="CSV file of the map (default: standard output)")
    _out_arg(p, "--worst-out", "CSV file of the worst point per speed")


def _chart_options(p) -> None:
    _model_args(p)
    p.add_argument(
        "--parameter",
        default="bending1.f_hz",
        choices=("bending1.f_hz", "bending1.zeta"),
        help="bending1.f_hz (free-free first bending frequency, Hz) or bending1.zeta",
    )
    p.add_argument(
        "--values", default="6:16:0.25", help="'first:last:step' or a comma-separated list"
    )
    _spectrum_arg(p)
    _coherence_arg(p, "partial")
    _speeds_arg(p, "90:396:3")
    _points_args(p, "candidate worst points: names or x,y in m")
    _definition_arg(p)
    p.add_argument(
        "--bound",
        type=_number("--bound", 1.0, 100.0, "-"),
        default=1.1,
        help="flexible/rigid ratio bound",
    )
    p.add_argument(
        "--tune",
        metavar="NAME",
        help="absorber design chart of this --equipment body instead: --values are its mount "
        "frequencies (Hz), --zetas its mount damping ratios; the worst index over points and "
        "speeds per cell, the optimum marked",
    )
    p.add_argument("--zetas", default="0.02:0.3:0.02", help="mount damping ratios for --tune")
    _out_arg(p, help_text="CSV file of the chart (default: standard output)")
    _out_arg(p, "--minimum-out", "CSV file of the minimum frequency per speed")


def _explore_options(p) -> None:
    p.add_argument("--vehicle", help=_VEHICLE_HELP + "; its _modes and _points files beside it")
    p.add_argument(
        "--modes", help="flexible-mode CSV or a mode set, UFF or CSV (default: <vehicle>_modes.csv)"
    )
    p.add_argument("--equipment", help="under-floor equipment CSV (bodies on mounts)")
    p.add_argument("--port", type=_count("--port"), default=5006, help="TCP port")
    p.add_argument(
        "--host", default="127.0.0.1", help="address to listen on (this machine only by default)"
    )
    p.add_argument("--show", action="store_true", help="open the page in the default browser")
    p.add_argument(
        "--blas-threads",
        type=_count("--blas-threads"),
        default=1,
        help="BLAS threads of the server (0: numpy's default)",
    )


def _data_options(p) -> None:
    p.add_argument(
        "relative",
        nargs="?",
        help="a file inside the data folder, e.g. vehicles/shinkansen100.csv (default: print "
        "the folder itself)",
    )
