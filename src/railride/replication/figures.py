"""The data behind every figure and table of the paper, as tidy pandas DataFrames.

Pure functions: they take already-loaded objects (a :class:`Setup` holding the vehicle, its
floor points and the track spectrum) and plain numbers, never read or write files and never
plot. The workflow (``workflow/scripts/``) loads the inputs, calls one function per figure,
writes the frame to ``results/data/figNN.csv`` and hands it to
:mod:`railride.replication.plots`.

Column names carry their units: ``f_hz``, ``v_kmh``, ``v_m_s``, ``psd_m2_s4_per_hz``
(vertical acceleration PSD, (m/s^2)^2/Hz), ``psd_rad2_s4_per_hz`` (roll acceleration PSD,
(rad/s^2)^2/Hz), ``x_m``, ``y_m``, ``wavelength_m``, ``n_cyc_per_m``.

Every spectrum is computed from one speed-independent frequency response per model
(:func:`railride.response.wheel_transfer`); only the track input depends on the speed.

Figure map (paper Sec. 4):

* 3, 4: vertical acceleration PSD at A (floor centre) and C (above the front bogie), 300 km/h,
  flexible vs rigid car body (:func:`psd_flexible_vs_rigid`).
* 5: PSD above the front bogie at several speeds (:func:`psd_speeds`) with the averaging
  frequencies of Eqs. 32-33 (:func:`averaging_table`).
* 6: top view of the car body (:func:`layout`).
* 7, 8: PSD at A, C, E and B, D, F (:func:`psd_points`).
* 9: rail coherence of the three models (:func:`coherence_curves`).
* 10: roll acceleration at C, three coherence models (:func:`roll_psd_coherence`).
* 11: vertical acceleration at D and F, three coherence models (:func:`psd_coherence`).
* 12-15: ride index against speed (:func:`ride_sweeps`, selected by :func:`select_sweeps`).
* Table 3: averaging frequencies and their distance to a car-body mode (:func:`table3`).
* Marks drawn on the figures: the vehicle's car-body modes (:func:`car_body_modes`), the
  paper's statements and quoted values from the claims table (:func:`paper_statements`,
  :func:`paper_values`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .. import track as trk
from ..frf import modes as model_modes
from ..model import VARIANTS, Model, build_variant
from ..parameters import FloorPoint, Vehicle
from ..report import markdown_table
from ..response import averaging_frequencies, output_psd, wheel_transfer
from ..ride import frequency_grid, ride_grid, ride_sweep
from ..units import KMH_PER_M_S

__all__ = [
    "COHERENCES",
    "Setup",
    "averaging_table",
    "car_body_modes",
    "coherence_curves",
    "layout",
    "paper_statements",
    "paper_values",
    "psd_coherence",
    "psd_flexible_vs_rigid",
    "psd_points",
    "psd_speeds",
    "ride_sweeps",
    "roll_psd_coherence",
    "select_sweeps",
    "table3",
    "table3_markdown",
]


#: The three rail-coherence models of Sec. 4.2, in the order they are plotted.
COHERENCES: tuple[str, ...] = trk.COHERENCE_MODELS


PSD_VERTICAL = "psd_m2_s4_per_hz"


PSD_ROLL = "psd_rad2_s4_per_hz"


@dataclass(frozen=True)
class Setup:
    """Loaded inputs shared by the figures.

    Attributes
    ----------
    vehicle : Vehicle
    points : dict of str to FloorPoint
        Named floor points (A-F of Fig. 6).
    spectrum : TrackSpectrum
    grid_options : tuple of (str, value)
        Keyword arguments of :func:`railride.grid.peak_grid` (``max_panel_hz``, ``order``, ...).
    """

    vehicle: Vehicle
    points: dict[str, FloorPoint]
    spectrum: trk.TrackSpectrum
    grid_options: tuple[tuple[str, float], ...] = ()

    def point(self, name: str) -> FloorPoint:
        """One floor point by name.

        Parameters
        ----------
        name : str
            A key of :attr:`points`.

        Returns
        -------
        FloorPoint

        Raises
        ------
        ValueError
            If there is no such point (the message lists the names).
        """
        try:
            return self.points[name]
        except KeyError:
            raise ValueError(f"point = {name!r}: expected one of {sorted(self.points)}") from None


def _kmh_to_m_s(v_kmh: float) -> float:
    return float(v_kmh) / KMH_PER_M_S


def _psd_frame(
    setup: Setup,
    variant: str,
    outputs: dict[str, str],
    f_band_hz: tuple[float, float],
    speeds_kmh: Sequence[float],
    coherences: Sequence[str],
    roll: bool = False,
    grid_models: Sequence[Model] = (),
) -> pd.DataFrame:
    """PSDs of floor points (vertical) or cross-sections (roll) for one model variant.

    ``outputs`` maps a label to a point name. One frequency response, reused for every speed
    and coherence model.
    """
    model, parts = build_variant(setup.vehicle, variant)
    rows = {}
    for label, name in outputs.items():
        p = setup.point(name)
        rows[label] = (
            model.roll_vector(p.x_m) if roll else model.body_vector(p.x_m, p.y_m, parts=parts)
        )
    grid = frequency_grid([model, *grid_models], *f_band_hz, **dict(setup.grid_options))
    wt = wheel_transfer(model, grid.f_hz, rows)
    frames = []
    for v_kmh in speeds_kmh:
        for coh in coherences:
            psd = output_psd(wt, setup.spectrum, _kmh_to_m_s(v_kmh), coh)
            for j, label in enumerate(wt.names):
                frames.append(
                    pd.DataFrame(
                        {
                            "body": variant,
                            "coherence": coh,
                            "point": label,
                            "v_kmh": float(v_kmh),
                            "f_hz": grid.f_hz,
                            PSD_ROLL if roll else PSD_VERTICAL: psd[:, j],
                        }
                    )
                )
    return pd.concat(frames, ignore_index=True)


def _shared_grid_models(setup: Setup, variants: Sequence[str]) -> list[Model]:
    return [build_variant(setup.vehicle, v)[0] for v in variants]


# ---------------------------------------------------------------------------- Figs. 3-5, 7, 8
def psd_flexible_vs_rigid(
    setup: Setup,
    point: str,
    v_kmh: float = 300.0,
    coherence: str = "partial",
    f_band_hz: tuple[float, float] = (0.5, 25.0),
) -> pd.DataFrame:
    """Figs. 3 and 4: vertical acceleration PSD at one point, flexible and rigid car body.

    Both curves share one frequency grid (refined around the poles of both models).

    Parameters
    ----------
    setup : Setup
        The vehicle, floor points, spectrum and grid options.
    point : str
        Floor point name.
    v_kmh : float
        Train speed, km/h.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.
    f_band_hz : (float, float)
        Frequency band of the curves, Hz.

    Returns
    -------
    DataFrame
        Columns ``body, coherence, point, v_kmh, f_hz, psd_m2_s4_per_hz`` (PSD in
        (m/s^2)^2/Hz).
    """
    variants = ("flexible", "rigid")
    shared = _shared_grid_models(setup, variants)
    return pd.concat(
        [
            _psd_frame(
                setup, v, {point: point}, f_band_hz, [v_kmh], [coherence], grid_models=shared
            )
            for v in variants
        ],
        ignore_index=True,
    )


def psd_speeds(
    setup: Setup,
    point: str,
    speeds_kmh: Sequence[float] = (180.0, 270.0, 300.0),
    coherence: str = "partial",
    f_band_hz: tuple[float, float] = (0.5, 25.0),
    variant: str = "flexible",
) -> pd.DataFrame:
    """Fig. 5: vertical acceleration PSD at one point for several speeds (one frequency response).

    Parameters
    ----------
    setup : Setup
        The vehicle, floor points, spectrum and grid options.
    point : str
        Floor point name.
    speeds_kmh : sequence of float
        Train speeds, km/h.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.
    f_band_hz : (float, float)
        Frequency band of the curves, Hz.
    variant : str
        Car-body variant, a key of :data:`VARIANTS`.

    Returns
    -------
    DataFrame
        Columns ``body, coherence, point, v_kmh, f_hz, psd_m2_s4_per_hz`` (PSD in
        (m/s^2)^2/Hz).
    """
    return _psd_frame(setup, variant, {point: point}, f_band_hz, speeds_kmh, [coherence])


def psd_points(
    setup: Setup,
    points: Sequence[str],
    v_kmh: float = 300.0,
    coherence: str = "partial",
    f_band_hz: tuple[float, float] = (0.5, 25.0),
    variant: str = "flexible",
) -> pd.DataFrame:
    """Figs. 7 and 8: vertical acceleration PSD at several points, one speed.

    Parameters
    ----------
    setup : Setup
        The vehicle, floor points, spectrum and grid options.
    points : sequence of str
        Floor point names.
    v_kmh : float
        Train speed, km/h.
    coherence : {"correlated", "uncorrelated", "partial"}
        Rail coherence model.
    f_band_hz : (float, float)
        Frequency band of the curves, Hz.
    variant : str
        Car-body variant, a key of :data:`VARIANTS`.

    Returns
    -------
    DataFrame
        Columns ``body, coherence, point, v_kmh, f_hz, psd_m2_s4_per_hz`` (PSD in
        (m/s^2)^2/Hz).
    """
    return _psd_frame(setup, variant, {p: p for p in points}, f_band_hz, [v_kmh], [coherence])


def averaging_table(vehicle: Vehicle, speeds_kmh: Sequence[float], f_max_hz: float) -> pd.DataFrame:
    """Bogie-base (Eq. 32) and wheel-base (Eq. 33) averaging frequencies up to ``f_max_hz``.

    Uses ``vehicle.bogie_spacing`` (2 Lb) and ``vehicle.wheelbase`` (2 Lw).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (its bogie spacing and wheelbase).
    speeds_kmh : sequence of float
        Train speeds, km/h.
    f_max_hz : float
        Highest frequency listed, Hz.

    Returns
    -------
    DataFrame
        Columns ``v_kmh, v_m_s, base, spacing_m, order, f_hz`` (``order`` is m or n of the
        equation).
    """
    rows = []
    for v_kmh in speeds_kmh:
        v = _kmh_to_m_s(v_kmh)
        for base, spacing in (("bogie", vehicle.bogie_spacing), ("wheel", vehicle.wheelbase)):
            for k, f in enumerate(averaging_frequencies(spacing, v, f_max_hz)):
                rows.append((float(v_kmh), v, base, spacing, k, float(f)))
    return pd.DataFrame(rows, columns=["v_kmh", "v_m_s", "base", "spacing_m", "order", "f_hz"])


# ---------------------------------------------------------------------------- Fig. 6
def layout(vehicle: Vehicle, points: dict[str, FloorPoint]) -> pd.DataFrame:
    """Fig. 6: top view of the car body, drawn from the parameter files.

    The body half-width is the largest ``|y|`` of the points (the side-wall points), or the
    secondary suspension arm if larger.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (length, bogie and wheelset positions, arms).
    points : dict of str to FloorPoint
        The floor points to mark.

    Returns
    -------
    DataFrame
        One row per drawn item: ``element`` (``body_corner``, ``centre_line``, ``bogie_centre``,
        ``secondary_spring``, ``wheelset``, ``wheel``, ``point``), ``name``, ``x_m`` (from the
        rear end), ``y_m`` (to the right).
    """
    half = max([abs(p.y_m) for p in points.values()] + [vehicle.bs, vehicle.bw])
    rows = []
    for name, (x, y) in {
        "rear_right": (0.0, half),
        "front_right": (vehicle.L, half),
        "front_left": (vehicle.L, -half),
        "rear_left": (0.0, -half),
    }.items():
        rows.append(("body_corner", name, x, y))
    rows.append(("centre_line", "rear", 0.0, 0.0))
    rows.append(("centre_line", "front", vehicle.L, 0.0))
    rows.append(("centre_of_mass", "Lc", vehicle.Lc, 0.0))
    for label, x in zip(("front", "rear"), vehicle.bogie_x):
        rows.append(("bogie_centre", label, x, 0.0))
        for side, s in (("right", 1.0), ("left", -1.0)):
            rows.append(("secondary_spring", f"{label}_{side}", x, s * vehicle.bs))
    for i, x in enumerate(vehicle.wheelset_x, start=1):
        rows.append(("wheelset", f"w{i}", x, 0.0))
        for side, s in (("right", 1.0), ("left", -1.0)):
            rows.append(("wheel", f"w{i}_{side}", x, s * vehicle.bw))
    for name, p in points.items():
        rows.append(("point", name, p.x_m, p.y_m))
    return pd.DataFrame(rows, columns=["element", "name", "x_m", "y_m"])


# ---------------------------------------------------------------------------- Figs. 9-11
def coherence_curves(
    spectrum: trk.TrackSpectrum,
    v_kmh: float = 300.0,
    f_band_hz: tuple[float, float] = (0.3, 100.0),
    n_points: int = 400,
    models: Sequence[str] = COHERENCES,
) -> pd.DataFrame:
    """Fig. 9: coherence between the right and left rails for each model.

    ``real_coherence`` is the signed ratio ``gamma = S_rl / S_rr`` of the cross- to the
    auto-spectral density of the rail irregularities (:func:`railride.track.coherence`;
    partial model ``(Sv - Sc)/(Sv + Sc)``, Eqs. 25, 27, 30-31), the number the paper's input
    matrix carries; ``magnitude_squared_coherence`` is ``|S_rl|^2 / (S_rr S_ll) = gamma^2``
    (:func:`railride.track.coherence_squared`), the signal-processing coherence.

    Sampled log-uniformly in temporal frequency at ``v_kmh``; the spatial frequency is
    :func:`railride.track.spatial_frequency` of it, the wavelength its inverse.

    Parameters
    ----------
    spectrum : TrackSpectrum
        The track spectrum.
    v_kmh : float
        Train speed, km/h.
    f_band_hz : (float, float)
        Frequency band of the curves, Hz.
    n_points : int
        Number of frequencies.
    models : sequence of str
        Rail coherence models.

    Returns
    -------
    DataFrame
        Columns ``coherence, v_kmh, f_hz, n_cyc_per_m, wavelength_m, real_coherence,
        magnitude_squared_coherence``.
    """
    f = np.geomspace(f_band_hz[0], f_band_hz[1], int(n_points))
    n = trk.spatial_frequency(f, _kmh_to_m_s(v_kmh))
    frames = [
        pd.DataFrame(
            {
                "coherence": m,
                "v_kmh": float(v_kmh),
                "f_hz": f,
                "n_cyc_per_m": n,
                "wavelength_m": 1.0 / n,
                "real_coherence": trk.coherence(spectrum, n, m),
                "magnitude_squared_coherence": trk.coherence_squared(spectrum, n, m),
            }
        )
        for m in models
    ]
    return pd.concat(frames, ignore_index=True)


def roll_psd_coherence(
    setup: Setup,
    point: str = "C",
    v_kmh: float = 300.0,
    f_band_hz: tuple[float, float] = (0.5, 25.0),
    coherences: Sequence[str] = COHERENCES,
    variant: str = "flexible",
) -> pd.DataFrame:
    """Fig. 10: roll angular acceleration PSD of the cross-section at a point, per coherence model.

    Parameters
    ----------
    setup : Setup
        The vehicle, floor points, spectrum and grid options.
    point : str
        Floor point name (its x sets the cross-section).
    v_kmh : float
        Train speed, km/h.
    f_band_hz : (float, float)
        Frequency band of the curves, Hz.
    coherences : sequence of str
        Rail coherence models.
    variant : str
        Car-body variant, a key of :data:`VARIANTS`.

    Returns
    -------
    DataFrame
        Columns ``body, coherence, point, v_kmh, f_hz, psd_rad2_s4_per_hz`` (PSD in
        (rad/s^2)^2/Hz).
    """
    return _psd_frame(setup, variant, {point: point}, f_band_hz, [v_kmh], coherences, roll=True)


def psd_coherence(
    setup: Setup,
    points: Sequence[str] = ("D", "F"),
    v_kmh: float = 300.0,
    f_band_hz: tuple[float, float] = (0.5, 25.0),
    coherences: Sequence[str] = COHERENCES,
    variant: str = "flexible",
) -> pd.DataFrame:
    """Fig. 11: vertical acceleration PSD at points, per coherence model.

    Parameters
    ----------
    setup : Setup
        The vehicle, floor points, spectrum and grid options.
    points : sequence of str
        Floor point names.
    v_kmh : float
        Train speed, km/h.
    f_band_hz : (float, float)
        Frequency band of the curves, Hz.
    coherences : sequence of str
        Rail coherence models.
    variant : str
        Car-body variant, a key of :data:`VARIANTS`.

    Returns
    -------
    DataFrame
        Columns ``body, coherence, point, v_kmh, f_hz, psd_m2_s4_per_hz`` (PSD in
        (m/s^2)^2/Hz).
    """
    return _psd_frame(setup, variant, {p: p for p in points}, f_band_hz, [v_kmh], coherences)


# ---------------------------------------------------------------------------- Figs. 12-15
def ride_sweeps(
    setup: Setup,
    speeds_m_s: Sequence[float],
    definition: str = "band_rms_4_20",
    variants: Sequence[str] = tuple(VARIANTS),
    coherences: Sequence[str] = COHERENCES,
    f_band_hz: tuple[float, float] = (0.1, 100.0),
) -> pd.DataFrame:
    """Ride index against speed at every point, for each model variant and coherence model.

    One frequency grid and response per variant (:func:`railride.ride.ride_grid`, resolving
    the slowest speed); all speeds and coherence models at once (:func:`railride.ride.ride_sweep`).

    Parameters
    ----------
    setup : Setup
        The vehicle, floor points, spectrum and grid options.
    speeds_m_s : sequence of float
        Speeds, m/s.
    definition : str
        Ride index, a key of :data:`railride.ride.DEFINITIONS`.
    variants : sequence of str
        Car-body variants, keys of :data:`VARIANTS`.
    coherences : sequence of str
        Rail coherence models.
    f_band_hz : (float, float)
        Band of the frequency grid, Hz (covering the definition's band).

    Returns
    -------
    DataFrame
        Columns ``body, coherence, point, v_m_s, v_kmh, index, definition, unit``.
    """
    speeds = np.asarray(speeds_m_s, dtype=float)
    frames = []
    for variant in variants:
        model, parts = build_variant(setup.vehicle, variant)
        grid = ride_grid(
            model, *f_band_hz, v_min_m_s=float(speeds.min()), **dict(setup.grid_options)
        )
        sweep = ride_sweep(
            model, grid, setup.points, setup.spectrum, speeds, coherences, definition, parts=parts
        )
        sweep.insert(0, "body", variant)
        frames.append(sweep)
    return pd.concat(frames, ignore_index=True)


def select_sweeps(
    sweeps: pd.DataFrame,
    points: Sequence[str],
    bodies: Sequence[str],
    coherences: Sequence[str],
) -> pd.DataFrame:
    """Rows of a :func:`ride_sweeps` frame for some points, car-body variants and coherences.

    Parameters
    ----------
    sweeps : DataFrame
        A :func:`ride_sweeps` frame.
    points : sequence of str
        Floor point names.
    bodies : sequence of str
        Car-body variants.
    coherences : sequence of str
        Rail coherence models.

    Returns
    -------
    DataFrame
        The matching rows (Figs. 12-15), index reset.

    Raises
    ------
    ValueError
        Naming what is missing, so a figure never silently plots nothing.
    """
    for col, wanted in (("point", points), ("body", bodies), ("coherence", coherences)):
        have = set(sweeps[col].unique())  # not set(column): that iterates in Python
        missing = sorted(set(wanted) - have)
        if missing:
            raise ValueError(f"{col} = {missing}: not in the ride sweeps (have {sorted(have)})")
    keep = (
        sweeps["point"].isin(points)
        & sweeps["body"].isin(bodies)
        & sweeps["coherence"].isin(coherences)
    )
    return sweeps.loc[keep].reset_index(drop=True)


# ---------------------------------------------------------------------------- Table 3
def table3(
    vehicle: Vehicle,
    speeds_kmh: Sequence[float],
    f_max_hz: float,
    mode_hz: float,
    tolerance_hz: float,
) -> pd.DataFrame:
    """Table 3: averaging frequencies (Eqs. 32-33), flagged when within ``tolerance_hz`` of a mode.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (bogie spacing, wheelbase).
    speeds_kmh : sequence of float
        Train speeds, km/h.
    f_max_hz : float
        Highest frequency listed, Hz.
    mode_hz : float
        The mode frequency compared with, Hz.
    tolerance_hz : float
        Distance within which a frequency is flagged, Hz.

    Returns
    -------
    DataFrame
        Columns ``v_kmh, v_m_s, base, spacing_m, order, f_hz, distance_to_mode_hz, near_mode``.
    """
    t = averaging_table(vehicle, speeds_kmh, f_max_hz)
    t["distance_to_mode_hz"] = (t["f_hz"] - mode_hz).abs()
    t["near_mode"] = t["distance_to_mode_hz"] <= tolerance_hz
    return t


def table3_markdown(
    frame: pd.DataFrame, mode_hz: float, tolerance_hz: float, digits: int = 2
) -> str:
    """Markdown rendering of :func:`table3`: one row per speed, flagged frequencies in bold.

    Parameters
    ----------
    frame : DataFrame
        A :func:`table3` frame.
    mode_hz : float
        The mode frequency the frame was flagged against, Hz (for the caption).
    tolerance_hz : float
        Its tolerance, Hz (for the caption).
    digits : int
        Decimals of the frequencies.

    Returns
    -------
    str
        The Markdown page (title, caption, table), ending in a newline.
    """
    lines = [
        "# Table 3: averaging frequencies at various speeds",
        "",
        (
            f"Bogie-base (Eq. 32, spacing {frame.loc[frame.base == 'bogie', 'spacing_m'].iloc[0]:g} m) and "
            f"wheel-base (Eq. 33, spacing {frame.loc[frame.base == 'wheel', 'spacing_m'].iloc[0]:g} m) "
            f"averaging frequencies in Hz; **bold**: within {tolerance_hz:g} Hz of the mode at {mode_hz:g} Hz."
        ),
        "",
    ]
    rows = []
    for v_kmh, group in frame.groupby("v_kmh", sort=True):
        cells = []
        for base in ("bogie", "wheel"):
            g = group[group["base"] == base].sort_values("order")
            cells.append(
                ", ".join(
                    f"**{f:.{digits}f}**" if near else f"{f:.{digits}f}"
                    for f, near in zip(g["f_hz"], g["near_mode"])
                )
            )
        rows.append((f"{v_kmh:g}", f"{group['v_m_s'].iloc[0]:.2f}", cells[0], cells[1]))
    header = ("speed (km/h)", "speed (m/s)", "bogie-base fb (Hz)", "wheel-base fw (Hz)")
    lines += markdown_table(header, rows, align="rrll")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------- marks
def _ordinal(k: int) -> str:
    return {1: "1st", 2: "2nd", 3: "3rd"}.get(k, f"{k}th")


def car_body_modes(vehicle: Vehicle) -> pd.DataFrame:
    """The vehicle's flexible car-body modes, as marked on the spectra (Figs. 3-5, 7, 8, 10, 11).

    ``f_free_hz`` is the free-free frequency of the modes file (the model's input); ``f_hz`` is
    the damped natural frequency of the same mode in the coupled model of the flexible car
    body on its suspension (:func:`railride.frf.modes`), where the spectra have their peaks
    (undamped if the coupled mode is overdamped).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (its modes file's modes).

    Returns
    -------
    DataFrame
        Columns ``kind, order, name, f_free_hz, f_hz, zeta`` (``zeta``: damping ratio in the
        coupled model, dimensionless). Empty for a rigid body.

    Raises
    ------
    ValueError
        If a mode of the vehicle is not found among the coupled model's named modes.
    """
    model, _ = build_variant(vehicle, "flexible")
    coupled = model_modes(model).set_index("name")
    rows = []
    for mode in sorted(vehicle.modes, key=lambda m: (m.f_hz, m.kind, m.order)):
        name = f"{_ordinal(mode.order)} {mode.kind}"
        key = f"car-body {name}"
        if key not in coupled.index:
            raise ValueError(
                f"mode {mode.kind} {mode.order}: not found among the coupled modes "
                f"{list(coupled.index)}"
            )
        row = coupled.loc[key].to_dict()
        f_hz = row["f_damped_hz"] if np.isfinite(row["f_damped_hz"]) else row["f_undamped_hz"]
        rows.append((mode.kind, mode.order, name, mode.f_hz, float(f_hz), float(row["zeta"])))
    return pd.DataFrame(rows, columns=["kind", "order", "name", "f_free_hz", "f_hz", "zeta"])


def _claim_rows(claims: pd.DataFrame, ids: Sequence[str]) -> pd.DataFrame:
    known = set(claims["id"])
    missing = [i for i in ids if i not in known]
    if missing:
        raise ValueError(f"claim id(s) {missing}: not in the claims table (have {sorted(known)})")
    return claims.set_index("id").loc[list(ids)]


def paper_statements(claims: pd.DataFrame, ids: Sequence[str]) -> pd.DataFrame:
    """The paper's statements about a figure, from the claims table (``data/targets/claims.csv``).

    Parameters
    ----------
    claims : DataFrame
        The claims table (:func:`railride.replication.claims.load_claims`).
    ids : sequence of str
        Claim ids, in the order wanted.

    Returns
    -------
    DataFrame
        Columns ``claim, section, statement, paper_value`` (as written in the table).
    """
    rows = _claim_rows(claims, ids)
    return pd.DataFrame(
        {
            "claim": list(ids),
            "section": rows["section"].astype(str).to_numpy(),
            "statement": rows["statement"].astype(str).to_numpy(),
            "paper_value": rows["paper_value"].astype(str).to_numpy(),
        }
    )


def paper_values(claims: pd.DataFrame, marks: Sequence[Mapping]) -> pd.DataFrame:
    """The paper's quoted ride indices to mark on a figure (Fig. 13), from the claims table.

    Parameters
    ----------
    claims : DataFrame
        The claims table (:func:`railride.replication.claims.load_claims`).
    marks : sequence of mapping
        Each names a claim (``claim``) and where the paper quotes it (``point``, ``body``,
        ``v_kmh`` in km/h); the value is the claim's ``paper_value``, which must be one number.

    Returns
    -------
    DataFrame
        Columns ``claim, point, body, v_kmh, index, statement``.

    Raises
    ------
    ValueError
        If a claim's paper value is not one number.
    """
    rows = []
    for mark in marks:
        row = _claim_rows(claims, [mark["claim"]]).iloc[0]
        try:
            value = float(row["paper_value"])
        except ValueError:
            raise ValueError(
                f"claim {mark['claim']!r}: paper_value {row['paper_value']!r} is not one number"
            ) from None
        rows.append(
            (
                mark["claim"],
                str(mark["point"]),
                str(mark["body"]),
                float(mark["v_kmh"]),
                value,
                str(row["statement"]),
            )
        )
    return pd.DataFrame(rows, columns=["claim", "point", "body", "v_kmh", "index", "statement"])
