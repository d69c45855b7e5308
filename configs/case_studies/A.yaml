# Case study A (Salter et al. 2019): predicted sickness at a grid of head positions through a saloon cabin,
# front and rear rows, Salter's standard task (look forward, read, look around and out, forward with gaze down),
# on the provocative test route. Grid lines and task durations are estimates chosen to cover the four seats and
# the aisle between them; the route takes ~4 min at its speed limits (40-60 km/h).
study: A
title: head positions through a saloon cabin, standard task, provocative route
vehicle: car_saloon
powertrain: ev_saloon
aero: car
route: salter_provocation
cabin: saloon
speed_kmh: {value: 60.0, unit: km/h, tag: estimate, source: 'cruise cap; the route speed limits (30-60 km/h) govern'}
duration_s: {value: 300.0, unit: s, tag: estimate, source: 'whole route (about 2.9 km) at its limits; the route end stops earlier'}
quick_duration_s: {value: 20.0, unit: s, tag: estimate, source: 'test/CI run'}
grid:
  x: {value: [0.3, 0.1, -0.35, -0.6, -0.8], unit: m, tag: estimate, source: 'front row (H-point x 0.1) to rear row (-0.8), clear of the seat backs'}
  y: {value: [0.38, 0.0, -0.38], unit: m, tag: estimate, source: 'left seat, centre line, right seat'}
  z_at_x: {value: [[0.1, -0.02], [-0.8, 0.03]], unit: m, tag: estimate, source: 'H-point heights of configs/cabins/saloon.yaml'}
quick_grid:
  x: {value: [0.1, -0.8], unit: m, tag: estimate, source: 'front and rear rows'}
  y: {value: [0.38], unit: m, tag: estimate, source: 'left seats'}
  z_at_x: {value: [[0.1, -0.02], [-0.8, 0.03]], unit: m, tag: estimate, source: 'H-point heights of configs/cabins/saloon.yaml'}
grid_gaze:
  kind: sequence
  segments:
  - {duration: {value: 30.0, unit: s, tag: estimate, source: 'standard task order from the paper; times estimated'}, gaze: {kind: fixed}}
  - {duration: {value: 120.0, unit: s, tag: estimate, source: 'standard task order from the paper; times estimated'}, gaze: {kind: read}}
  - {duration: {value: 60.0, unit: s, tag: estimate, source: 'standard task order from the paper; times estimated'}, gaze: {kind: look_around}}
  - {duration: 1.0, gaze: {kind: fixed, pitch: {value: 0.2618, unit: rad, tag: estimate, source: 'forward with the gaze 15 deg down'}}}
salter_weights: salter_original
svc_parameters: svc_in1
vision_every: 1
road_seed: 0
