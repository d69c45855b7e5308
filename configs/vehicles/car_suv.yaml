# Range Rover Velar-like SUV (the second car of Salter et al.): estimates from spec/car_and_powertrain.md
# and research/vehicle_bridge_params.md §5.1. Springs and dampers are per wheel, unsprung masses per axle.
name: suv
description: "Range Rover Velar-like air-sprung SUV, 1950 kg; estimated parameters"
sprung_mass: {value: 1710.0, unit: kg, tag: computed, source: "mass 1950 kg [R] minus 4 x 60 kg unsprung [E], spec car table"}
unsprung_mass_front_axle: {value: 120.0, unit: kg, tag: estimate, source: "2 x 60 kg per corner, spec car table"}
unsprung_mass_rear_axle: {value: 120.0, unit: kg, tag: estimate, source: "2 x 60 kg per corner, spec car table"}
cog_to_front_axle: {value: 1.437, unit: m, tag: computed, source: "wheelbase 2.874 m [V] at a 50/50 split, spec car table"}
cog_to_rear_axle: {value: 1.437, unit: m, tag: computed, source: "wheelbase 2.874 m [V] at a 50/50 split, spec car table"}
sprung_cog_height: {value: 0.68, unit: m, tag: estimate, source: "CoG height 0.68 m, spec car table (taken for the sprung body)"}
roll_centre_height_front: {value: 0.08, unit: m, tag: estimate, source: "typical double-wishbone front roll centre"}
roll_centre_height_rear: {value: 0.12, unit: m, tag: estimate, source: "typical multi-link rear roll centre"}
wheel_radius: {value: 0.37, unit: m, tag: estimate, source: "255/50 R20 class tyre"}
roll_inertia: {value: 900.0, unit: kg m^2, tag: estimate, source: "spec car table, I_x"}
pitch_inertia: {value: 3600.0, unit: kg m^2, tag: estimate, source: "spec car table, I_y"}
yaw_inertia: {value: 3800.0, unit: kg m^2, tag: estimate, source: "spec car table, I_z"}
track_front: {value: 1.64, unit: m, tag: recalled, source: "research/vehicle_bridge_params.md §5.1, track ~1.64 m"}
track_rear: {value: 1.64, unit: m, tag: recalled, source: "research/vehicle_bridge_params.md §5.1, track ~1.64 m"}
spring_rate_front: {value: 29000.0, unit: N/m, tag: computed, source: "wheel rate per corner for 1.3 Hz, spec car table [C/E]"}
spring_rate_rear: {value: 29000.0, unit: N/m, tag: computed, source: "wheel rate per corner for 1.3 Hz, spec car table [C/E]"}
damping_front: {value: 2100.0, unit: N s/m, tag: estimate, source: "damping per corner (zeta ~ 0.3), spec car table [C/E]"}
damping_rear: {value: 2100.0, unit: N s/m, tag: estimate, source: "damping per corner (zeta ~ 0.3), spec car table [C/E]"}
anti_roll_stiffness_front: {value: 40000.0, unit: N m/rad, tag: estimate, source: "sized for a roll gradient of about 7 deg/g with air springs and tyres"}
anti_roll_stiffness_rear: {value: 20000.0, unit: N m/rad, tag: estimate, source: "sized for a roll gradient of about 7 deg/g with air springs and tyres"}
tyre_radial_stiffness: {value: 290000.0, unit: N/m, tag: estimate, source: "spec car table"}
cornering_stiffness_per_load_front: {value: 16.5, unit: 1/rad, tag: computed, source: "79 kN/rad per tyre (spec range 70-110 kN/rad [E]) over the static tyre load 4782 N; lower front than rear for a mild understeer"}
cornering_stiffness_per_load_rear: {value: 20.5, unit: 1/rad, tag: computed, source: "98 kN/rad per tyre (spec range 70-110 kN/rad [E]) over the static tyre load 4782 N"}
friction_coefficient: {value: 1.0, unit: '-', tag: estimate, source: "peak mu dry, research/vehicle_bridge_params.md §5.1"}
rolling_resistance_coefficient: {value: 0.011, unit: '-', tag: estimate, source: "SUV tyre on asphalt"}
drag_coefficient: {value: 0.32, unit: '-', tag: recalled, source: "spec car table"}
frontal_area: {value: 2.7, unit: m^2, tag: recalled, source: "spec car table"}
seats:  # seat-base points from the sprung CoG, body frame (x forward, y left, z up) [m]; estimate
  - {x: 0.15, y: 0.40, z: 0.00}
  - {x: 0.15, y: -0.40, z: 0.00}
  - {x: -0.80, y: 0.40, z: 0.05}
  - {x: -0.80, y: -0.40, z: 0.05}
