# Intercity coach cabin with the report's four seats (driver, passengers front, middle, rear)
# and rows of unoccupied double seats (boxes) at 0.8 m pitch either side of the aisle.
# Body frame: metres from the sprung-body CoG, x forward, y left, z up (as occupant points and
# configs/vehicles/*). Polygons: (y, z) on front/rear walls, (x, z) on side walls, (x, y) on the roof.
# Every value is an engineering estimate for the class (tag estimate), sized from the vehicle config's
# seats and CoG height; see envs/occupants/cabin.py for the model.
name: bus
description: Intercity coach (Chalmers 13-DOF bus), driver and three passengers; estimated cabin
shell:
  floor_z: {value: 0.0, unit: m, tag: estimate, source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'}
  roof_z: {value: 2.05, unit: m, tag: estimate, source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'}
  half_width: {value: 1.22, unit: m, tag: estimate, source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'}
  front_wall:
    value:
    - [6.75, 0.0]
    - [6.65, 2.05]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  rear_wall:
    value:
    - [-6.3, 0.0]
    - [-6.3, 2.05]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  front_openings:
  - name: windscreen
    vertices:
      value:
      - [-1.15, 0.55]
      - [1.15, 0.55]
      - [1.15, 1.95]
      - [-1.15, 1.95]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  left_openings: &id001
  - name: side window at x -6.0
    vertices:
      value:
      - [-6.0, 0.8]
      - [-4.6, 0.8]
      - [-4.6, 1.85]
      - [-6.0, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x -4.5
    vertices:
      value:
      - [-4.5, 0.8]
      - [-3.1, 0.8]
      - [-3.1, 1.85]
      - [-4.5, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x -3.0
    vertices:
      value:
      - [-3.0, 0.8]
      - [-1.6, 0.8]
      - [-1.6, 1.85]
      - [-3.0, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x -1.5
    vertices:
      value:
      - [-1.5, 0.8]
      - [-0.10000000000000009, 0.8]
      - [-0.10000000000000009, 1.85]
      - [-1.5, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x +0.0
    vertices:
      value:
      - [0.0, 0.8]
      - [1.4, 0.8]
      - [1.4, 1.85]
      - [0.0, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x +1.5
    vertices:
      value:
      - [1.5, 0.8]
      - [2.9, 0.8]
      - [2.9, 1.85]
      - [1.5, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x +3.0
    vertices:
      value:
      - [3.0, 0.8]
      - [4.4, 0.8]
      - [4.4, 1.85]
      - [3.0, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x +4.5
    vertices:
      value:
      - [4.5, 0.8]
      - [5.9, 0.8]
      - [5.9, 1.85]
      - [4.5, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  - name: side window at x +6.0
    vertices:
      value:
      - [6.0, 0.8]
      - [7.4, 0.8]
      - [7.4, 1.85]
      - [6.0, 1.85]
      unit: m
      tag: estimate
      source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  right_openings: *id001
seats:
- name: driver
  h_point:
    value: [5.91, 0.65, 0.47]
    unit: m
    tag: verified
    source: 'Chalmers report seat offsets (bus13dof.md: s1..s8); H-point 0.07 m above the seat base of bus_intercity.yaml'
- name: passenger_front
  h_point:
    value: [5.2103, -0.8, 0.47]
    unit: m
    tag: verified
    source: 'Chalmers report seat offsets (bus13dof.md: s1..s8); H-point 0.07 m above the seat base of bus_intercity.yaml'
- name: passenger_middle
  h_point:
    value: [-0.5, -0.8, 0.47]
    unit: m
    tag: verified
    source: 'Chalmers report seat offsets (bus13dof.md: s1..s8); H-point 0.07 m above the seat base of bus_intercity.yaml'
- name: passenger_rear
  h_point:
    value: [-5.4647, 0.4, 0.47]
    unit: m
    tag: verified
    source: 'Chalmers report seat offsets (bus13dof.md: s1..s8); H-point 0.07 m above the seat base of bus_intercity.yaml'
seat_shape:
  eye_height: {value: 0.7, unit: m, tag: estimate, source: 'estimate: seated eye 0.70 m above the H-point'}
dashboard:
  name: dashboard
  centre:
    value: [6.45, 0.0, 0.275]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
  size:
    value: [0.5, 2.4, 0.55]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report)'
boxes:
- name: seat row +4.4 left
  centre:
    value: [4.19, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +4.4 right
  centre:
    value: [4.19, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +3.6 left
  centre:
    value: [3.39, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +3.6 right
  centre:
    value: [3.39, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +2.8 left
  centre:
    value: [2.59, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +2.8 right
  centre:
    value: [2.59, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +2.0 left
  centre:
    value: [1.79, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +2.0 right
  centre:
    value: [1.79, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +1.2 left
  centre:
    value: [0.99, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +1.2 right
  centre:
    value: [0.99, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +0.4 left
  centre:
    value: [0.19, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row +0.4 right
  centre:
    value: [0.19, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -0.4 left
  centre:
    value: [-0.61, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -1.2 left
  centre:
    value: [-1.41, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -1.2 right
  centre:
    value: [-1.41, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -2.0 left
  centre:
    value: [-2.21, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -2.0 right
  centre:
    value: [-2.21, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -2.8 left
  centre:
    value: [-3.01, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -2.8 right
  centre:
    value: [-3.01, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -3.6 left
  centre:
    value: [-3.81, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -3.6 right
  centre:
    value: [-3.81, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -4.4 left
  centre:
    value: [-4.61, 0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -4.4 right
  centre:
    value: [-4.61, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
- name: seat row -5.2 right
  centre:
    value: [-5.41, -0.7, 0.88]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
  size:
    value: [0.12, 0.95, 0.82]
    unit: m
    tag: estimate
    source: 'estimate: 12-13 m intercity coach interior, CoG 1.1725 m (Chalmers report); double seat back and headrest, 0.8 m seat pitch'
