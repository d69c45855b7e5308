# PPO on kinetosis/CarRoute-v0, carroute_salter (balanced), speed factor + steering + regen share, from a DAgger clone
# as ppo_carroute_dagger, but trained on five routes: the scenario's salter_provocation and four more (13 or 12 of
# the 64 envs each), none of T2's (choice_short_curvy, choice_long_smooth), so T2 stays a test of generalisation
# (learning benchmark target T1-routes):
#   kinetosis train ppo_carroute_routes
# Why: the clones of one route drive T2's routes 21-34 % slower than the comfort driver where their demonstrator
# takes +1.8 % and -1.2 %. Measured: README, learning benchmark, T1-routes.
kinetosis/CarRoute-v0:
  env_kwargs: {scenario: carroute_salter}
  n_envs: 64
  n_timesteps: 1000000
  policy: MlpPolicy
  policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, log_std_init: -4.0}  # tanh, SB3's PPO default
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
  learning_rate: 5.0e-5
  n_steps: 256
  batch_size: 2048
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
kinetosis:
  algo: ppo
  seed: 0
  eval: {freq: 65536, episodes: 4}
  checkpoint_freq: 327680
  torch_threads: 1
  stagger_seconds: 240
  imitate:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.27,lateral_jerk_max=0.38,accel_max=1.02,decel_max=1.83,planning_decel=0.68,jerk_max=0.28,regen_share=1"
    timesteps: 131072
    epochs: 20
    rounds: 2
  train_routes: [salter_circuit, urban_loop, choice_rough_shortcut, slalom_900s]
