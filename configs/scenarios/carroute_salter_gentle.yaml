# carroute_salter at the reward preset `gentle` (configs/rewards/gentle.yaml: the worst occupant's MSDV at twice
# balanced's price), the scenario of learning target T1-gentle (benchmarks/learning.py); everything else, the
# reward reference included, is carroute_salter's: the saloon with the battery-electric powertrain on Salter et
# al.'s provocation route, speed + steering correction + regen share, four occupants, Wf MSDV on seat x, y, z.
vehicle: car_saloon
powertrain: ev_saloon
aero: car
route: salter_provocation
storm: none
wind: false
deck_motion: false
occupants:
  - {name: driver, seat: 0}
  - {name: front_passenger, seat: 1}
  - {name: rear_left, seat: 2}
  - {name: rear_right, seat: 3}
action_mode: speed_factor+steer+regen
# a quarter of the env default (0.02 rad): full scale is then a lateral acceleration of about v² · 0.005/L, 0.4 m/s²
# for the car at 15 m/s and 0.3 m/s² for the coach at 22 m/s, as large as the gust loads a correction must meet,
# while exploration noise on a larger range shook the occupants and the lane [estimate]
steer_correction_max: 0.005
initial_speed_kmh: 40.0
msdv_axes: [x, y, z]
comfort_preset: iso_comfort
reward_preset: gentle  # prices in seconds of travel time: configs/rewards/gentle.yaml
reward_reference:  # where the preset's prices become weights (envs/reward.py, priced_weights)
  distance: {value: 2448.0, unit: m, tag: computed, source: 'the route''s length, which the speed-limit driver completes'}
  travel_time: {value: 230.6, unit: s, tag: computed, source: 'speed-limit driver, mean of seeds 1000-1019 (kinetosis.agents.reward_reference)'}
  msdv_squared: {value: 20.154, unit: m^2/s^3, tag: computed, source: 'speed-limit driver, mean of seeds 1000-1019 (kinetosis.agents.reward_reference)'}
  comfort_dose: {value: 128.98, unit: m^2/s^3, tag: computed, source: 'speed-limit driver, mean of seeds 1000-1019 (kinetosis.agents.reward_reference)'}
