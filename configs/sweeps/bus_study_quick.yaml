# The bus_study matrix with 20 s of driving per episode and one seed, for CI and a first look: the same
# 5 speeds x wind on/off x 1- and 2-year storm x four occupants, 20 episodes of 200 policy steps.
name: bus_study_quick
description: "bus_study with 20 s episodes and one seed (CI)"
env: bus
base:
  route: bjornafjorden
  max_episode_seconds: 20.0  # s of driving per episode
grid:
  speed_kmh: [36, 54, 72, 90, 108]
  wind: [true, false]
  storm: [1_year, 2_year]
seeds: [0]
policy:
  name: baseline:constant_speed
metrics: [msdv_z, incidence, comfort_value]
