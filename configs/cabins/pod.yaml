# Automated pod cabin: rearward-facing front bench, forward-facing rear bench (Salter case B).
# The privacy screen stands ahead of the front bench's backs: it hides the front window from the
# forward-facing rear bench, not the rear window from the rearward-facing front bench.
# Body frame: metres from the sprung-body CoG, x forward, y left, z up (as occupant points and
# configs/vehicles/*). Polygons: (y, z) on front/rear walls, (x, z) on side walls, (x, y) on the roof.
# Every value is an engineering estimate for the class (tag estimate), sized from the vehicle config's
# seats and CoG height; see envs/occupants/cabin.py for the model.
name: pod
description: Automated low-speed pod, face-to-face benches of three; estimated geometry
shell:
  floor_z: {value: -0.35, unit: m, tag: estimate, source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'}
  roof_z: {value: 1.55, unit: m, tag: estimate, source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'}
  half_width: {value: 1.0, unit: m, tag: estimate, source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'}
  front_wall:
    value:
    - [1.95, -0.35]
    - [1.9, 1.55]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  rear_wall:
    value:
    - [-1.95, -0.35]
    - [-1.9, 1.55]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  front_openings:
  - name: front window
    vertices:
      value:
      - [-0.9, 0.0]
      - [0.9, 0.0]
      - [0.9, 1.45]
      - [-0.9, 1.45]
      unit: m
      tag: estimate
      source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  rear_openings:
  - name: rear window
    vertices:
      value:
      - [-0.9, 0.0]
      - [0.9, 0.0]
      - [0.9, 1.45]
      - [-0.9, 1.45]
      unit: m
      tag: estimate
      source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  left_openings: &id001
  - name: rear side window
    vertices:
      value:
      - [-1.75, 0.15]
      - [-0.65, 0.15]
      - [-0.65, 1.45]
      - [-1.75, 1.45]
      unit: m
      tag: estimate
      source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  - name: door window
    vertices:
      value:
      - [-0.55, 0.15]
      - [0.55, 0.15]
      - [0.55, 1.45]
      - [-0.55, 1.45]
      unit: m
      tag: estimate
      source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  - name: front side window
    vertices:
      value:
      - [0.65, 0.15]
      - [1.75, 0.15]
      - [1.75, 1.45]
      - [0.65, 1.45]
      unit: m
      tag: estimate
      source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  right_openings: *id001
seats:
- name: front bench left
  h_point:
    value: [1.05, 0.55, -0.1]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m; seat base of car_pod.yaml + 0.10 m'
  facing: rearward
- name: front bench centre
  h_point:
    value: [1.05, 0.0, -0.1]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m; seat base of car_pod.yaml + 0.10 m'
  facing: rearward
- name: front bench right
  h_point:
    value: [1.05, -0.55, -0.1]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m; seat base of car_pod.yaml + 0.10 m'
  facing: rearward
- name: rear bench left
  h_point:
    value: [-1.05, 0.55, -0.1]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m; seat base of car_pod.yaml + 0.10 m'
  facing: forward
- name: rear bench centre
  h_point:
    value: [-1.05, 0.0, -0.1]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m; seat base of car_pod.yaml + 0.10 m'
  facing: forward
- name: rear bench right
  h_point:
    value: [-1.05, -0.55, -0.1]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m; seat base of car_pod.yaml + 0.10 m'
  facing: forward
seat_shape:
  eye_height: {value: 0.7, unit: m, tag: estimate, source: 'estimate: seated eye 0.70 m above the H-point'}
  backrest_width: {value: 0.5, unit: m, tag: estimate, source: 'estimate: bench place width'}
privacy_screen:
  name: driver privacy screen
  centre:
    value: [1.5, 0.0, 0.8]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
  size:
    value: [0.03, 1.9, 1.3]
    unit: m
    tag: estimate
    source: 'estimate: automated shuttle pod interior (Navya/EZ10 class, body 2.65 m high), CoG 0.75 m'
