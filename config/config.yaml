# Configuration of the railride workflow. Every number that shapes a result is here (or in
# the tracked vehicle/point files). Validated against workflow/schemas/config.schema.yaml:
# an unknown key or an out-of-range value stops the run with a message naming the key.

# ---- inputs (tracked files: editing them reruns what depends on them)
vehicle: data/vehicles/shinkansen100.csv          # Table 2
modes: data/vehicles/shinkansen100_modes.csv      # flexible modes 9.84 / 15.12 / 13.42 Hz
points: data/vehicles/shinkansen100_points.csv    # floor points A-F (Fig. 6)
spectrum: fra6              # FRA class 6 (docs/errata.md E9: Table 1 as printed is ~10x low); or paper_table1, fra1..fra6, german_low/high, a CSV path
coherence: partial          # default rail coherence for Figs. 3-8, 12-14: correlated | uncorrelated | partial
ride_index: wb_rms          # the paper's index (docs/errata.md E8); key of railride.ride.DEFINITIONS

# ---- frequency grid (railride.grid.peak_grid; refined around every lightly damped pole)
grid:
  max_panel_hz: 0.5
  relative_panel: 0.1
  order: 8
  refine: 5

# ---- spectra (Figs. 3-5, 7, 8, 10, 11)
psd:
  v_kmh: 300.0              # Sec. 4.1: "a train speed of 300 km/h"
  f_min_hz: 0.5
  f_max_hz: 25.0

# Car-body modes are marked on the spectra (Figs. 3-5, 7, 8, 10, 11) from the vehicle's modes
# file, at their frequencies in the coupled model (railride.replication.figures.car_body_modes).
# The paper's statements and quoted values shown on a figure are rows of the claims table
# (data/targets/claims.csv), named here by their id; the figure quotes them, it does not copy
# numbers from this file.
fig03:
  point: A
  claims: [fig3_b1_peak_A, fig3_no_b2_A]
fig04:
  point: C
  claims: [fig4_b2_C]
fig05:
  point: C
  speeds_kmh: [180.0, 270.0, 300.0]
fig07: {points: [A, C, E]}
fig08: {points: [B, D, F]}
fig09:
  v_kmh: 300.0
  f_min_hz: 0.3
  f_max_hz: 100.0
  n_points: 400
fig10: {point: C}
fig11: {points: [D, F]}
fig12: {points: [A, C, E]}
fig13:
  points: [B, D, F]
  paper_values:             # where the paper quotes these claims' values (Sec. 4.3)
    - {claim: F_rigid_298, point: F, body: rigid, v_kmh: 298.8}
    - {claim: F_flexible_298, point: F, body: flexible, v_kmh: 298.8}
fig14: {point: F}
fig15: {points: [D, F]}

# ---- ride index against speed (Figs. 12-15): 25-110 m/s (90-396 km/h)
ride:
  f_min_hz: 0.1             # integration band of the response (covers every definition)
  f_max_hz: 100.0
  speeds:
    min_m_s: 25.0
    max_m_s: 110.0
    step_m_s: 0.25          # 341 speeds; 83 m/s lies on the grid
    include_m_s: [83.0]     # 298.8 km/h, the paper's worst speed (Sec. 4.3)
  marks_kmh: [298.8]        # speeds marked on the plots

# ---- Table 3 (Eqs. 32-33)
table3:
  speeds_kmh: [180.0, 270.0, 300.0]
  f_max_hz: 25.0
  mode: {kind: bending, order: 2}   # the 2nd bending mode (15.12 Hz) from the modes file
  tolerance_hz: 1.6         # paper: 16.67 Hz at 300 km/h is "about 1.5 Hz" from 15.12 Hz

# ---- Fig. 16 (NOT in the paper): the time-domain simulator (railride.simulate) against the
# frequency-domain chain. Gaussian track records (track.synthesise_profile method "gaussian"),
# flexible car body, the coherence above; band = the ride index's (EN 12299 Wb, 0.4-100 Hz).
# Short records keep the job at ~3 s: the error bars are their 95 % statistical uncertainty.
# (The accuracy checks with long records are in tests/test_simulate.py and benchmarks/.)
fig16:
  points: [A, F]
  seed: 1
  f_min_hz: 0.4
  f_max_hz: 100.0
  psd:                      # left panels: Welch PSD of one record vs the analytic PSD
    v_kmh: 300.0
    record_s: 400.0
    segment_s: 20.0         # 20 non-overlapping Hann segments: chi-square band with 40 dof
    f_max_hz: 30.0          # plotted range
  index:                    # right panel: Wb r.m.s. against speed
    speeds_kmh: [120.0, 180.0, 240.0, 300.0, 360.0]
    record_s: 120.0
    step_kmh: 2.0           # frequency-domain curve

# ---- readings scan (railride.replication.readings; factors and levels are declared there, docs/errata.md R)
readings:
  y_scan: {min_m: 0.0, max_m: 1.69, step_m: 0.01}   # side-wall y reported at the default reading
  # The reading the figures, Table 3 and Fig. 16 use (README "Replication status"):
  #   null: the files above as they are (the preferred level of every factor);
  #   default: the scan's default reading (railride.replication.readings.DEFAULT_READING);
  #   {direction: trailing, y_side_m: 1.1, ...}: those levels, the others as in the files.
  # A reading sets the vehicle's arms and bending modal mass, the side-wall y and end of the
  # points, the spectrum's amplitude and cross-level, and ride_index (and the speed step when
  # it names one) in place of the keys above; the readings scan and the validation's first
  # columns always use the files.
  figures_at: null

# ---- design studies beyond the paper (separate targets; `snakemake --cores 2` does not build
# them). Outputs under results/studies/; README "Design studies" lists the targets.
studies:
  sheets: [damping, bending]          # config/studies/<name>.yaml -> target study_<name>
  sensitivity: config/studies/sensitivity.yaml   # target `sensitivity`
  floor_map:                          # target `floor_map`
    speeds_kmh: [240.0, 298.8, 360.0]
    coherence: partial
    half_width_m: 1.69                # the side walls of points B, D, F (docs/errata.md E5)
    dx_m: 0.1                         # heat-map grid (2,000+ points; one frequency response)
    dy_m: 0.1
    coarse_m: 0.5                     # worst point: coarse grid, then refined to tol_m
    tol_m: 0.01
  charts:                             # target `charts`
    speeds_kmh: "90:396:3"
    coherence: partial
    points: [A, B, C, D, E, F]
    f_hz: "6:16:0.25"                 # free-free bending1.f_hz (the modes file's input), Hz
    zeta: [0.003, 0.005, 0.008, 0.012, 0.02, 0.03, 0.05, 0.08]
    bound: 1.1                        # flexible/rigid ratio for the minimum-frequency curve
