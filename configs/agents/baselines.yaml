# Baseline controllers (agents/controllers.py, make_baseline). Units: km/h for the user-facing constant
# speed, SI otherwise; regen_share is the share of each braking done by the motor (0..1), used only where the
# scenario's action_mode has a regen_share action. The speed-limit driver takes every gain and limit from the
# scenario's own DriverParams (envs/vehicles/driver.py); "regen_first" is that driver with regen_share 1.
constant_speed:
  speed_kmh: {value: 60.0, unit: km/h, tag: estimate, source: "a mid-range default; best_constant_speed searches 36-108 km/h"}
  speed_gain: {value: 0.5, unit: 1/s, tag: estimate, source: "as the baseline driver's k_p: a 2 s time constant, well below the ride modes"}
  regen_share: {value: 0.5, unit: "-", tag: estimate, source: "half of each braking by the motor (action 0, the middle of the range)"}
speed_limit:
  regen_share: {value: 0.5, unit: "-", tag: estimate, source: "as constant_speed, so that regen_first differs from it only in the share"}
comfort:
  lateral_accel_max: {value: 1.2, unit: m/s^2, tag: estimate, source: "within the 1.0-1.5 m/s^2 of issue 5 item 7; below the driver's 2.0"}
  lateral_jerk_max: {value: 0.6, unit: m/s^3, tag: estimate, source: "spec car_and_powertrain.md jerk <= 0.5-1 m/s^3 (longitudinal), taken for lateral jerk too"}
  accel_max: {value: 0.7, unit: m/s^2, tag: estimate, source: "gentler than the driver's 1.0 m/s^2"}
  decel_max: {value: 1.5, unit: m/s^2, tag: recalled, source: "spec car_and_powertrain.md: comfortable deceleration <= 1.5-2 m/s^2 (low end)"}
  planning_decel: {value: 0.8, unit: m/s^2, tag: estimate, source: "gentler than the driver's 1.0 m/s^2; its braking distance at 80 km/h (309 m) exceeds the 275 m preview, where decel_max takes over"}
  jerk_max: {value: 0.5, unit: m/s^3, tag: recalled, source: "spec car_and_powertrain.md: jerk <= 0.5-1 m/s^3 (low end)"}
  speed_integral_gain: {value: 0.0, unit: 1/s^2, tag: estimate, source: "no integrator: the env's powertrain already takes out drag, rolling resistance and grade, and the driver's 0.05 overshoots a curve speed by ~3 %"}
  regen_share: {value: 0.5, unit: "-", tag: estimate, source: "constant, as the other blended baselines"}
