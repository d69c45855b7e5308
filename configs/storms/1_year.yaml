# 1-year storm on the Bjørnafjorden floating bridge (shared/spec/excitation.md, Wind and Floating bridge).
name: 1_year
description: >-
  1-year storm: 10-min mean wind 24.1 m/s at deck height (14.5 m) with N400/Kaimal turbulence, and the
  deck-motion RMS per mode of configs/bridges/bjornafjorden.yaml.
wind:
  mean_speed: {value: 24.1, unit: m/s, tag: computed, source: "U(z) = 1.07*0.17*ln(z/0.01)*C_prob*24.3 m/s at z = 14.5 m, the 1-year value; costabm/floating_bridge_inhomogeneous_skew_winds buffeting.py U_bar_func (NPRA design basis rev 0, 2018)"}
  direction_deg: {value: 270.0, unit: deg, tag: estimate, source: "meteorological from-direction (clockwise from north): from the west, across the north-south crossing"}
  reference_height: {value: 14.5, unit: m, tag: verified, source: "deck (shear centre) height, costabm simple_5km_bridge_geometry.py"}
  turbulence_intensity:
    u: {value: 0.137, unit: "1", tag: computed, source: "I_u = 1/ln(z/z0), z = 14.5 m, z0 = 0.01 m; buffeting.py Ii_func"}
    v: {value: 0.115, unit: "1", tag: computed, source: "I_v = 0.84 I_u; buffeting.py Ii_func"}
    w: {value: 0.082, unit: "1", tag: computed, source: "I_w = 0.60 I_u; buffeting.py Ii_func"}
  length_scale:
    u: {value: 112.0, unit: m, tag: computed, source: "xL_u = 100 (z/10)^0.3 at z = 14.5 m; buffeting.py iLj_func"}
    v: {value: 28.0, unit: m, tag: computed, source: "xL_v = xL_u/4; buffeting.py iLj_func (N400)"}
    w: {value: 9.33, unit: m, tag: computed, source: "xL_w = xL_u/12; buffeting.py iLj_func (N400)"}
  spectrum_constant:
    u: {value: 6.8, unit: "1", tag: verified, source: "A_u; buffeting.py Ai_func"}
    v: {value: 9.4, unit: "1", tag: verified, source: "A_v; buffeting.py Ai_func"}
    w: {value: 9.4, unit: "1", tag: verified, source: "A_w; buffeting.py Ai_func"}
  air_density: {value: 1.25, unit: kg/m^3, tag: verified, source: "buffeting.py"}
  gust:
    peak_factor: {value: 3.0, unit: "1", tag: estimate, source: "Chinese-hat peak ΔU = g σ_u, g 2.8-3.5 (vehicle_bridge_params.md §2.3)"}
    e_folding_time: {value: 2.3, unit: s, tag: estimate, source: "xL_u/(2 Ū), inside the spec's xL_u/(3Ū) to xL_u/Ū"}
    cosine_length: {value: 30.0, unit: m, tag: estimate, source: "1-cos gust length L_g 10-50 m (bridge exit, tower wake), vehicle_bridge_params.md §2.3"}
deck_motion:
  # Estimates [E], chosen inside the spec's ranges (excitation.md, Deck-motion magnitudes) so that a vehicle
  # at mid-span sees vertical σ ≈ 0.06-0.08 m and vertical acceleration σ ≈ 0.1 m/s² peaking near 0.2 Hz,
  # lateral σ ≈ 0.4-0.5 m at 40-85 s, roll σ ≈ 0.2°. The 2-year values are the 1-year ones × (25.7/24.1)² ≈ 1.14
  # (buffeting response ∝ Ū²).
  lateral: {value: [0.45, 0.30, 0.20, 0.15], unit: m, tag: estimate, source: "excitation.md: lateral dynamic σ 0.2-1 m at 40-100 s"}
  vertical: {value: [0.040, 0.040, 0.035, 0.030, 0.025], unit: m, tag: estimate, source: "excitation.md: vertical σ 0.05-0.3 m, acceleration σ 0.05-0.2 m/s²"}
  roll_deg: {value: [0.20, 0.15, 0.12], unit: deg, tag: estimate, source: "excitation.md: roll σ 0.1-0.5°"}
