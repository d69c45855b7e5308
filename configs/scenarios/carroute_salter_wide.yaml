# carroute_salter with the speed channel's floor at 0.5 instead of 0.7 (action -1 -> half the driver's target
# speed), the scenario of learning target T1-wide (benchmarks/learning.py); everything else, the reward reference
# included, is carroute_salter's: the saloon with the battery-electric powertrain on Salter et al.'s provocation
# route, speed + steering correction + regen share, four occupants, Wf MSDV on seat x, y and z combined.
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
# at 0.7 the lowest factor still asks the env's speed loop for more than the comfort driver's gentle start where the
# limit is far above the start speed (choice_long_smooth: 90 km/h from 40 km/h, 0.93 m/s² commanded against the
# comfort driver's 0.7), so no policy could drive that start as gently; at 0.5 the comfort driver asked through the
# channel drives as itself there (MSDV 1.402 against 1.403 m/s^1.5, README, learning benchmark) [computed]
speed_factor_min: 0.5
# a quarter of the env default (0.02 rad): full scale is then a lateral acceleration of about v² · 0.005/L, 0.4 m/s²
# for the car at 15 m/s and 0.3 m/s² for the coach at 22 m/s, as large as the gust loads a correction must meet,
# while exploration noise on a larger range shook the occupants and the lane [estimate]
steer_correction_max: 0.005
initial_speed_kmh: 40.0
msdv_axes: [x, y, z]
comfort_preset: iso_comfort
reward_preset: balanced  # prices in seconds of travel time: configs/rewards/balanced.yaml
reward_reference:  # where the preset's prices become weights (envs/reward.py, priced_weights)
  distance: {value: 2448.0, unit: m, tag: computed, source: 'the route''s length, which the speed-limit driver completes'}
  travel_time: {value: 230.6, unit: s, tag: computed, source: 'speed-limit driver, mean of seeds 1000-1019 (kinetosis.agents.reward_reference)'}
  msdv_squared: {value: 20.154, unit: m^2/s^3, tag: computed, source: 'speed-limit driver, mean of seeds 1000-1019 (kinetosis.agents.reward_reference)'}
  comfort_dose: {value: 128.98, unit: m^2/s^3, tag: computed, source: 'speed-limit driver, mean of seeds 1000-1019 (kinetosis.agents.reward_reference)'}
