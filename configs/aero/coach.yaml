# Intercity coach, quasi-steady coefficients against yaw angle (spec excitation.md, Wind; research
# vehicle_bridge_params.md §2.2). The bus report plots CFD coefficients (Sekulić 2021) without tabulating
# them; these curves follow the spec's parametric coach shape and are estimates [E] until better data.
name: coach
description: Intercity coach (IK-301-like, 12 m), parametric estimate of the Sekulić 2021 CFD curves.
reference: "A = frontal area (bus report: 8.23 m²), L = wheelbase (8.375 m)"
yaw_angle_deg: {value: [0, 10, 20, 30, 35, 40, 50, 60, 70, 80, 90], unit: deg, tag: estimate, source: "grid"}
drag: {value: [0.50, 0.55, 0.60, 0.62, 0.62, 0.60, 0.50, 0.38, 0.25, 0.12, 0.0], unit: "1", tag: estimate, source: "C_d(0) ≈ 0.5 (spec), peaking near 30° and vanishing at 90°"}
side: {value: [0.0, 1.0, 2.0, 3.0, 3.5, 3.75, 4.05, 4.25, 4.4, 4.48, 4.5], unit: "1", tag: estimate, source: "C_s ≈ 0.1/deg to 35°, levelling to 4.5 at 90° (side/frontal area ratio × 0.8-1.0)"}
lift: {value: [0.0, 0.15, 0.35, 0.6, 0.72, 0.85, 1.05, 1.2, 1.3, 1.35, 1.35], unit: "1", tag: estimate, source: "C_l rising to ≈ 1-1.5 at high yaw (spec)"}
roll: {value: [0.0, 0.239, 0.478, 0.717, 0.836, 0.896, 0.968, 1.016, 1.052, 1.071, 1.076], unit: "1", tag: estimate, source: "C_R = C_s h_cp/L, h_cp = 2.0 m (0.55 × 3.7 m body height), L = 8.375 m (spec)"}
pitch: {value: [0.0, 0.03, 0.05, 0.06, 0.06, 0.06, 0.05, 0.04, 0.03, 0.015, 0.0], unit: "1", tag: estimate, source: "small pitching moment; zero at 90° for the fore-aft continuation"}
yaw: {value: [0.0, 0.08, 0.16, 0.22, 0.24, 0.25, 0.23, 0.18, 0.12, 0.06, 0.0], unit: "1", tag: estimate, source: "C_Y peaking at 30-50° (centre of pressure ahead of mid-length, spec)"}
