# Case study C (Salter et al. 2019): display height, high vs low screen, slalom at 25 km/h for 900 s in a
# mid-size saloon; the front passenger reads the whole ride. The low display sits 0.35 m below the eye at 0.45 m
# (a tablet on the lap, gaze 38 deg down), the high one 0.10 m below at 0.55 m (a head-up mounted screen, 10 deg
# down): estimates of the two set-ups.
study: C
title: high vs low display, slalom 25 km/h, mid-size saloon
vehicle: car_saloon
powertrain: ev_saloon
aero: car
route: slalom_900s
cabin: saloon
speed_kmh: {value: 25.0, unit: km/h, tag: recalled, source: 'Salter et al. 2019 case C: 25 km/h'}
duration_s: {value: 900.0, unit: s, tag: recalled, source: 'Salter et al. 2019 case C: 900 s'}
quick_duration_s: {value: 20.0, unit: s, tag: estimate, source: 'test/CI run'}
conditions:
- name: high display
  seat: front right
  gaze:
    kind: read
    display_distance: {value: 0.55, unit: m, tag: estimate, source: 'mounted screen ahead of the passenger'}
    display_drop: {value: 0.10, unit: m, tag: estimate, source: 'screen centre 10 cm below the eye'}
- name: low display
  seat: front right
  gaze:
    kind: read
    display_distance: {value: 0.45, unit: m, tag: estimate, source: 'tablet held on the lap'}
    display_drop: {value: 0.35, unit: m, tag: estimate, source: 'tablet centre 35 cm below the eye'}
salter_weights: salter_original
svc_parameters: svc_in1
vision_every: 1
road_seed: 0
