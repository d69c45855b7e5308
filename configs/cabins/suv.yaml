# SUV cabin (the Range Rover Velar of Salter et al. 2019).
# Body frame: metres from the sprung-body CoG, x forward, y left, z up (as occupant points and
# configs/vehicles/*). Polygons: (y, z) on front/rear walls, (x, z) on side walls, (x, y) on the roof.
# Every value is an engineering estimate for the class (tag estimate), sized from the vehicle config's
# seats and CoG height; see envs/occupants/cabin.py for the model.
name: suv
description: Range Rover Velar-like SUV, four seats; estimated geometry
shell:
  floor_z: {value: -0.25, unit: m, tag: estimate, source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'}
  roof_z: {value: 0.92, unit: m, tag: estimate, source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'}
  half_width: {value: 0.76, unit: m, tag: estimate, source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'}
  front_wall:
    value:
    - [0.95, 0.52]
    - [0.25, 0.92]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
  rear_wall:
    value:
    - [-1.55, 0.45]
    - [-1.25, 0.92]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
  front_openings:
  - name: windscreen
    vertices:
      value:
      - [-0.7, 0.53]
      - [0.7, 0.53]
      - [0.6, 0.9]
      - [-0.6, 0.9]
      unit: m
      tag: estimate
      source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
  rear_openings:
  - name: rear window
    vertices:
      value:
      - [-0.58, 0.5]
      - [0.58, 0.5]
      - [0.5, 0.88]
      - [-0.5, 0.88]
      unit: m
      tag: estimate
      source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
  left_openings: &id001
  - name: front door window
    vertices:
      value:
      - [-0.25, 0.52]
      - [0.75, 0.52]
      - [0.25, 0.86]
      - [-0.25, 0.86]
      unit: m
      tag: estimate
      source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
  - name: rear door window
    vertices:
      value:
      - [-1.2, 0.54]
      - [-0.35, 0.54]
      - [-0.35, 0.86]
      - [-1.05, 0.86]
      unit: m
      tag: estimate
      source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
  right_openings: *id001
seats:
- name: front left
  h_point:
    value: [0.15, 0.4, 0.08]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m; seat base of car_suv.yaml + 0.08 m'
  facing: forward
- name: front right
  h_point:
    value: [0.15, -0.4, 0.08]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m; seat base of car_suv.yaml + 0.08 m'
  facing: forward
- name: rear left
  h_point:
    value: [-0.8, 0.4, 0.13]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m; seat base of car_suv.yaml + 0.08 m'
  facing: forward
- name: rear right
  h_point:
    value: [-0.8, -0.4, 0.13]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m; seat base of car_suv.yaml + 0.08 m'
  facing: forward
seat_shape:
  eye_height: {value: 0.7, unit: m, tag: estimate, source: 'estimate: seated eye 0.70 m above the H-point'}
dashboard:
  name: dashboard
  centre:
    value: [0.72, 0.0, 0.25]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
  size:
    value: [0.46, 1.52, 0.5]
    unit: m
    tag: estimate
    source: 'estimate: Range Rover Velar-class SUV interior (height 1.665 m), CoG 0.68 m'
