# Mid-size saloon cabin (the Jaguar XE of Salter et al. 2019).
# Body frame: metres from the sprung-body CoG, x forward, y left, z up (as occupant points and
# configs/vehicles/*). Polygons: (y, z) on front/rear walls, (x, z) on side walls, (x, y) on the roof.
# Every value is an engineering estimate for the class (tag estimate), sized from the vehicle config's
# seats and CoG height; see envs/occupants/cabin.py for the model.
name: saloon
description: Jaguar XE-like mid-size saloon, four seats; estimated geometry
shell:
  floor_z: {value: -0.25, unit: m, tag: estimate, source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'}
  roof_z: {value: 0.87, unit: m, tag: estimate, source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'}
  half_width: {value: 0.72, unit: m, tag: estimate, source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'}
  front_wall:
    value:
    - [0.9, 0.5]
    - [0.2, 0.87]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m; windscreen raked ~62 deg'
  rear_wall:
    value:
    - [-1.45, 0.42]
    - [-0.95, 0.87]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'
  front_openings:
  - name: windscreen
    vertices:
      value:
      - [-0.66, 0.51]
      - [0.66, 0.51]
      - [0.55, 0.85]
      - [-0.55, 0.85]
      unit: m
      tag: estimate
      source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'
  rear_openings:
  - name: rear window
    vertices:
      value:
      - [-0.55, 0.47]
      - [0.55, 0.47]
      - [0.45, 0.83]
      - [-0.45, 0.83]
      unit: m
      tag: estimate
      source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'
  left_openings: &id001
  - name: front door window
    vertices:
      value:
      - [-0.25, 0.5]
      - [0.7, 0.5]
      - [0.2, 0.82]
      - [-0.25, 0.82]
      unit: m
      tag: estimate
      source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'
  - name: rear door window
    vertices:
      value:
      - [-1.05, 0.52]
      - [-0.35, 0.52]
      - [-0.35, 0.82]
      - [-0.85, 0.82]
      unit: m
      tag: estimate
      source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'
  right_openings: *id001
seats:
- name: front left
  h_point:
    value: [0.1, 0.38, -0.02]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m; seat base of car_saloon.yaml + 0.08 m'
  facing: forward
- name: front right
  h_point:
    value: [0.1, -0.38, -0.02]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m; seat base of car_saloon.yaml + 0.08 m'
  facing: forward
- name: rear left
  h_point:
    value: [-0.8, 0.38, 0.03]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m; seat base of car_saloon.yaml + 0.08 m'
  facing: forward
- name: rear right
  h_point:
    value: [-0.8, -0.38, 0.03]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m; seat base of car_saloon.yaml + 0.08 m'
  facing: forward
seat_shape:
  eye_height: {value: 0.7, unit: m, tag: estimate, source: 'estimate: seated eye 0.70 m above the H-point (sitting eye height less hip)'}
dashboard:
  name: dashboard
  centre:
    value: [0.68, 0.0, 0.24]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'
  size:
    value: [0.44, 1.44, 0.48]
    unit: m
    tag: estimate
    source: 'estimate: Jaguar XE-class saloon interior (length 4.69 m, height 1.42 m), CoG 0.52 m'
