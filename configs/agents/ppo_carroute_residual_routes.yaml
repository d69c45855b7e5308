# ppo_carroute_residual trained on four more routes besides carroute_salter's, none of T2's (learning benchmark
# target T1-residual-routes; T1-routes did the same for the DAgger clone):
#   kinetosis train ppo_carroute_residual_routes
# The 64 envs are split over the five routes (13 or 12 each), each route priced by balanced at its own speed-limit
# reference drive; evaluation and best/ stay on carroute_salter. rl-zoo3 ignores the kinetosis section, so it would
# train a plain policy on carroute_salter alone from this file. Measured: README, learning benchmark.
kinetosis/CarRoute-v0:
  env_kwargs: {scenario: carroute_salter}
  n_envs: 64
  n_timesteps: 1000000
  policy: MlpPolicy
  policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, log_std_init: -3.0}  # tanh, SB3's PPO default
  normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
  learning_rate: 1.0e-4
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
  train_routes: [salter_circuit, urban_loop, choice_rough_shortcut, slalom_900s]
  residual:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.27,lateral_jerk_max=0.38,accel_max=1.02,decel_max=1.83,planning_decel=0.68,jerk_max=0.28,regen_share=1"
    scale: 0.5
