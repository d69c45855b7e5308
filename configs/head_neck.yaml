# Seated head–neck model (envs/occupants/head_neck.py): a rigid head on a 3-DOF neck (fore-aft, vertical, pitch).
# Head inertia, geometry and the fore-aft joint are estimates for a 50th-percentile seated adult. The five
# "computed" fields are fitted by kinetosis.envs.occupants.head_neck.fit_parameters to the target curve below
# over 0.5-20 Hz (scipy.optimize.least_squares on log|T|); refit with:
#   python -c "from kinetosis.envs.occupants.head_neck import *; print(fit_parameters(load_head_neck()))"
name: seated_head_neck
description: "Seated occupant, no backrest, head on a 3-DOF neck fitted to the mean seat-to-head vertical transmissibility"
target:
  source: >-
    Mean seat-to-head vertical transmissibility modulus of seated subjects (feet supported, no backrest),
    Boileau, Wu & Rakheja (1998) J. Sound Vib. 215(4) 841-862, the basis of the idealised values of ISO 5982:2001;
    points recalled from the published curve, not copied from the standard's table
  tag: recalled
  frequencies_hz: [0.5, 1.0, 2.0, 3.0, 4.0, 4.5, 5.0, 5.5, 6.3, 8.0, 10.0, 12.5, 16.0, 20.0]
  transmissibility: [1.0, 1.02, 1.08, 1.2, 1.38, 1.45, 1.47, 1.42, 1.3, 1.0, 0.75, 0.55, 0.42, 0.35]
parameters:
  head_mass: {value: 4.5, unit: kg, tag: estimate, source: "head alone, ≈ 6.5 % of a 70-kg adult (anthropometric tables)"}
  head_inertia: {value: 0.025, unit: kg m^2, tag: estimate, source: "head pitch inertia about its CoG, adult"}
  cog_forward: {value: 0.0792921, unit: m, tag: computed, source: "fitted to the target curve (fit_parameters)"}
  cog_height: {value: 0.12, unit: m, tag: estimate, source: "head CoG above the lower-neck pivot (C7/T1)"}
  pivot_forward: {value: -0.05, unit: m, tag: estimate, source: "C7/T1 behind the seat point, upright sitting"}
  pivot_height: {value: 0.6, unit: m, tag: estimate, source: "C7/T1 above the seat surface, 50th-percentile sitting height"}
  eye_forward: {value: 0.1, unit: m, tag: estimate, source: "eyes ahead of the lower-neck pivot"}
  eye_height: {value: 0.16, unit: m, tag: estimate, source: "eyes above the lower-neck pivot"}
  fore_aft_stiffness: {value: 710.0, unit: N/m, tag: estimate, source: "head fore-aft mode ≈ 2 Hz: m (2π 2 Hz)²"}
  fore_aft_damping: {value: 34.0, unit: N s/m, tag: estimate, source: "damping ratio ≈ 0.3 of the fore-aft mode"}
  vertical_stiffness: {value: 11851.44, unit: N/m, tag: computed, source: "fitted to the target curve (fit_parameters)"}
  vertical_damping: {value: 237.9886, unit: N s/m, tag: computed, source: "fitted to the target curve (fit_parameters)"}
  pitch_stiffness: {value: 95.94264, unit: N m/rad, tag: computed, source: "fitted to the target curve (fit_parameters)"}
  pitch_damping: {value: 2.597730, unit: N m s/rad, tag: computed, source: "fitted to the target curve (fit_parameters)"}
