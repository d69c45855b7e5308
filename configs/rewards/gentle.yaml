# Reward preset "gentle": as balanced (see its header), with the worst occupant's MSDV priced at twice balanced's, so
# that smooth driving is worth its small cost in time on the car: on carroute_salter a family of gentler drivers
# (lower lateral-jerk, jerk and planning-deceleration limits, driven through the speed_factor channel) cuts MSDV by
# 15-19 % against the comfort driver at -0.4 to +0.9 % of its travel time, and at balanced's prices their return is
# within 1 % of faster, sicker drives (README, learning section).
description: a smooth ride first for a commuter trip, travel time a close second
second: {value: 0.001, unit: 1/s, tag: estimate, source: 'as balanced'}
msdv_price: {value: 60.0, unit: s per m/s^1.5, tag: estimate, source: 'twice balanced: a 10 % cut of the car''s worst-occupant MSDV from the comfort driver''s is then worth about 12 s, 5 % of its travel time (python benchmarks/learning.py --prices)'}
comfort_price: {value: 30.0, unit: s per m/s^2, tag: estimate, source: 'as balanced'}
energy_price: {value: 20.0, unit: s per MJ, tag: estimate, source: 'as balanced'}
lane_price: {value: 20.0, unit: s per m^2 s, tag: estimate, source: 'as balanced'}
speed_excess_price: {value: 100.0, unit: s per m^2/s, tag: estimate, source: 'as balanced'}
failure_price: {value: 10000.0, unit: s, tag: estimate, source: 'as balanced'}
