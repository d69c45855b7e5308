# Saloon car (Jaguar XE-like), quasi-steady coefficients against yaw angle (spec car_and_powertrain.md:
# C_d 0.26 [V], A ≈ 2.2 m² [R]). The yaw dependence is an estimate [E] of typical saloon-car curves.
name: car
description: Saloon car (Jaguar XE-like), parametric estimate.
reference: "A = frontal area (≈ 2.2 m²), L = wheelbase (2.835 m)"
yaw_angle_deg: {value: [0, 10, 20, 30, 40, 50, 60, 70, 80, 90], unit: deg, tag: estimate, source: "grid"}
drag: {value: [0.26, 0.28, 0.31, 0.33, 0.33, 0.30, 0.24, 0.16, 0.08, 0.0], unit: "1", tag: estimate, source: "C_d(0) = 0.26 (Jaguar XE, carenthusiast.com) [V]; yaw shape estimated"}
side: {value: [0.0, 0.40, 0.85, 1.30, 1.65, 1.95, 2.20, 2.35, 2.45, 2.50], unit: "1", tag: estimate, source: "≈ 0.04/deg at small yaw, levelling to side/frontal area ratio × 0.8 ≈ 2.5"}
lift: {value: [0.10, 0.15, 0.30, 0.50, 0.70, 0.85, 0.95, 1.0, 1.0, 1.0], unit: "1", tag: estimate, source: "saloon lift rising with yaw"}
roll: {value: [0.0, 0.085, 0.18, 0.275, 0.35, 0.41, 0.465, 0.50, 0.52, 0.53], unit: "1", tag: estimate, source: "C_R = C_s h_cp/L, h_cp = 0.6 m, L = 2.835 m"}
pitch: {value: [0.02, 0.03, 0.05, 0.06, 0.06, 0.05, 0.04, 0.03, 0.015, 0.0], unit: "1", tag: estimate, source: "small pitching moment; zero at 90° for the fore-aft continuation"}
yaw: {value: [0.0, 0.05, 0.10, 0.13, 0.14, 0.13, 0.11, 0.08, 0.04, 0.0], unit: "1", tag: estimate, source: "C_Y peaking near 40°"}
