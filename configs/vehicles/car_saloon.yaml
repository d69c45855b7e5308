# Jaguar XE-like saloon (the car of Salter et al.): estimates from spec/car_and_powertrain.md and
# research/vehicle_bridge_params.md §5.1. Springs and dampers are per wheel, unsprung masses per axle.
name: saloon
description: "Jaguar XE-like rear-drive saloon, 1600 kg; estimated parameters"
sprung_mass: {value: 1420.0, unit: kg, tag: computed, source: "mass 1600 kg [R] minus 4 x 45 kg unsprung [E], spec car table"}
unsprung_mass_front_axle: {value: 90.0, unit: kg, tag: estimate, source: "2 x 45 kg per corner, spec car table"}
unsprung_mass_rear_axle: {value: 90.0, unit: kg, tag: estimate, source: "2 x 45 kg per corner, spec car table"}
cog_to_front_axle: {value: 1.4175, unit: m, tag: computed, source: "wheelbase 2.835 m [R] at a 50/50 split, spec car table"}
cog_to_rear_axle: {value: 1.4175, unit: m, tag: computed, source: "wheelbase 2.835 m [R] at a 50/50 split, spec car table"}
sprung_cog_height: {value: 0.52, unit: m, tag: estimate, source: "CoG height 0.52 m, spec car table (taken for the sprung body)"}
roll_centre_height_front: {value: 0.06, unit: m, tag: estimate, source: "typical double-wishbone front roll centre"}
roll_centre_height_rear: {value: 0.10, unit: m, tag: estimate, source: "typical multi-link rear roll centre"}
wheel_radius: {value: 0.33, unit: m, tag: estimate, source: "225/45 R18 class tyre"}
roll_inertia: {value: 650.0, unit: kg m^2, tag: estimate, source: "spec car table, I_x"}
pitch_inertia: {value: 2800.0, unit: kg m^2, tag: estimate, source: "spec car table, I_y"}
yaw_inertia: {value: 3000.0, unit: kg m^2, tag: estimate, source: "spec car table, I_z"}
track_front: {value: 1.60, unit: m, tag: recalled, source: "research/vehicle_bridge_params.md §5.1, track ~1.60 m"}
track_rear: {value: 1.60, unit: m, tag: recalled, source: "research/vehicle_bridge_params.md §5.1, track ~1.60 m"}
spring_rate_front: {value: 24000.0, unit: N/m, tag: computed, source: "wheel rate per corner for 1.3 Hz, spec car table [C/E]"}
spring_rate_rear: {value: 24000.0, unit: N/m, tag: computed, source: "wheel rate per corner for 1.3 Hz, spec car table [C/E]"}
damping_front: {value: 1800.0, unit: N s/m, tag: estimate, source: "damping per corner (zeta ~ 0.3), spec car table [C/E]"}
damping_rear: {value: 1800.0, unit: N s/m, tag: estimate, source: "damping per corner (zeta ~ 0.3), spec car table [C/E]"}
anti_roll_stiffness_front: {value: 25000.0, unit: N m/rad, tag: estimate, source: "sized for a roll gradient of about 7 deg/g with springs and tyres"}
anti_roll_stiffness_rear: {value: 12000.0, unit: N m/rad, tag: estimate, source: "sized for a roll gradient of about 7 deg/g with springs and tyres"}
tyre_radial_stiffness: {value: 250000.0, unit: N/m, tag: estimate, source: "spec car table"}
cornering_stiffness_per_load_front: {value: 17.0, unit: 1/rad, tag: computed, source: "67 kN/rad per tyre (spec range 60-90 kN/rad, 17-22 x F_z [E]) over the static tyre load 3924 N; lower front than rear for a mild understeer"}
cornering_stiffness_per_load_rear: {value: 21.0, unit: 1/rad, tag: computed, source: "82 kN/rad per tyre (spec range 60-90 kN/rad, 17-22 x F_z [E]) over the static tyre load 3924 N"}
friction_coefficient: {value: 1.0, unit: '-', tag: estimate, source: "peak mu dry, research/vehicle_bridge_params.md §5.1"}
rolling_resistance_coefficient: {value: 0.010, unit: '-', tag: estimate, source: "low-rolling-resistance passenger tyre on asphalt"}
drag_coefficient: {value: 0.26, unit: '-', tag: verified, source: "spec car table (carenthusiast.com, Jaguar XE)"}
frontal_area: {value: 2.2, unit: m^2, tag: recalled, source: "spec car table"}
seats:  # seat-base points from the sprung CoG, body frame (x forward, y left, z up) [m]; estimate
  - {x: 0.10, y: 0.38, z: -0.10}
  - {x: 0.10, y: -0.38, z: -0.10}
  - {x: -0.80, y: 0.38, z: -0.05}
  - {x: -0.80, y: -0.38, z: -0.05}
