# Automated pod: a small low-speed electric shuttle (about 15 km/h to 40 km/h, up to ~10 seated, face-to-face
# benches). Every value is an engineering estimate for the class (Navya Arma / EasyMile EZ10 size), not a
# specific vehicle. Springs and dampers are per wheel, unsprung masses per axle.
name: pod
description: "Automated low-speed shuttle pod, 2400 kg, face-to-face seating; estimated parameters"
sprung_mass: {value: 2200.0, unit: kg, tag: estimate, source: "kerb ~2400 kg for the class minus unsprung"}
unsprung_mass_front_axle: {value: 100.0, unit: kg, tag: estimate, source: "2 x 50 kg per corner (hub-motor-free axle)"}
unsprung_mass_rear_axle: {value: 100.0, unit: kg, tag: estimate, source: "2 x 50 kg per corner"}
cog_to_front_axle: {value: 1.45, unit: m, tag: estimate, source: "symmetric pod, wheelbase ~2.9 m"}
cog_to_rear_axle: {value: 1.45, unit: m, tag: estimate, source: "symmetric pod, wheelbase ~2.9 m"}
sprung_cog_height: {value: 0.75, unit: m, tag: estimate, source: "floor battery, tall glazed body ~2.65 m"}
roll_centre_height_front: {value: 0.10, unit: m, tag: estimate, source: "class estimate"}
roll_centre_height_rear: {value: 0.10, unit: m, tag: estimate, source: "class estimate"}
wheel_radius: {value: 0.32, unit: m, tag: estimate, source: "class estimate"}
roll_inertia: {value: 1500.0, unit: kg m^2, tag: estimate, source: "box body 2.1 m x 2.6 m, m (w^2 + h^2)/12 x 0.6"}
pitch_inertia: {value: 4500.0, unit: kg m^2, tag: estimate, source: "about 0.95 m l_f l_r"}
yaw_inertia: {value: 4800.0, unit: kg m^2, tag: estimate, source: "about m l_f l_r"}
track_front: {value: 1.75, unit: m, tag: estimate, source: "body width ~2.1 m"}
track_rear: {value: 1.75, unit: m, tag: estimate, source: "body width ~2.1 m"}
spring_rate_front: {value: 42000.0, unit: N/m, tag: computed, source: "1.3 Hz body bounce on 550 kg per corner in series with the tyre"}
spring_rate_rear: {value: 42000.0, unit: N/m, tag: computed, source: "1.3 Hz body bounce on 550 kg per corner in series with the tyre"}
damping_front: {value: 2900.0, unit: N s/m, tag: computed, source: "zeta 0.3 on 42 kN/m and 550 kg"}
damping_rear: {value: 2900.0, unit: N s/m, tag: computed, source: "zeta 0.3 on 42 kN/m and 550 kg"}
anti_roll_stiffness_front: {value: 50000.0, unit: N m/rad, tag: estimate, source: "limits roll of the tall body to about 7 deg/g"}
anti_roll_stiffness_rear: {value: 50000.0, unit: N m/rad, tag: estimate, source: "limits roll of the tall body to about 7 deg/g"}
tyre_radial_stiffness: {value: 300000.0, unit: N/m, tag: estimate, source: "light-commercial tyre"}
cornering_stiffness_per_load_front: {value: 15.0, unit: 1/rad, tag: estimate, source: "light-commercial tyre, C_alpha/F_z; lower front than rear for a mild understeer"}
cornering_stiffness_per_load_rear: {value: 17.0, unit: 1/rad, tag: estimate, source: "light-commercial tyre, C_alpha/F_z"}
friction_coefficient: {value: 0.9, unit: '-', tag: estimate, source: "dry asphalt, commercial tyre"}
rolling_resistance_coefficient: {value: 0.012, unit: '-', tag: estimate, source: "light-commercial tyre on asphalt"}
drag_coefficient: {value: 0.80, unit: '-', tag: estimate, source: "bluff box body"}
frontal_area: {value: 5.0, unit: m^2, tag: estimate, source: "2.1 m x 2.65 m x 0.9"}
seats:  # seat-base points from the sprung CoG, body frame (x forward, y left, z up) [m]; face-to-face benches
  - {x: 1.05, y: 0.55, z: -0.20}
  - {x: 1.05, y: 0.00, z: -0.20}
  - {x: 1.05, y: -0.55, z: -0.20}
  - {x: -1.05, y: 0.55, z: -0.20}
  - {x: -1.05, y: 0.00, z: -0.20}
  - {x: -1.05, y: -0.55, z: -0.20}
