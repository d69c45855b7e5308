# No storm: still air and a still deck. Aerodynamic drag from the vehicle's own speed remains.
name: none
description: No wind (still air) and no deck motion.
wind:
  mean_speed: {value: 0.0, unit: m/s, tag: estimate, source: "still air"}
  direction_deg: {value: 0.0, unit: deg, tag: estimate, source: "irrelevant in still air"}
  reference_height: {value: 14.5, unit: m, tag: verified, source: "deck height, costabm simple_5km_bridge_geometry.py"}
  turbulence_intensity: {u: 0.0, v: 0.0, w: 0.0}
  length_scale:
    u: {value: 112.0, unit: m, tag: computed, source: "xL_u = 100 (z/10)^0.3 at 14.5 m; unused in still air"}
    v: {value: 28.0, unit: m, tag: computed, source: "xL_u/4"}
    w: {value: 9.33, unit: m, tag: computed, source: "xL_u/12"}
  spectrum_constant: {u: 6.8, v: 9.4, w: 9.4}
  air_density: {value: 1.25, unit: kg/m^3, tag: verified, source: "buffeting.py"}
  gust:
    peak_factor: {value: 3.0, unit: "1", tag: estimate, source: "ΔU = g σ_u = 0 in still air"}
    e_folding_time: {value: 2.3, unit: s, tag: estimate, source: "unused in still air"}
    cosine_length: {value: 30.0, unit: m, tag: estimate, source: "vehicle_bridge_params.md §2.3"}
deck_motion: null
