# SAC on kinetosis/CarRoute-v0, carroute_salter (balanced), speed factor + steering + regen share, as a residual on
# the comfort driver of ppo_carroute_residual (learning benchmark target T1-residual):
#   kinetosis train sac_carroute_residual
# sac_carroute_dagger's SAC without the clone: the env receives clip(u + 0.5 a, -1, 1), u the driver's action, a the
# policy's, whose mean starts at zero. Its first learning_starts steps are SB3's uniform random actions, so the
# residual explores ±0.5 around the driver before the critic has data. rl-zoo3 ignores the kinetosis section, so it
# would train a plain policy from this file. Measured: README, learning benchmark, T1-residual.
kinetosis/CarRoute-v0:
  env_kwargs: {scenario: carroute_salter}
  n_envs: 64
  n_timesteps: 200000
  policy: MlpPolicy
  policy_kwargs: {net_arch: [256, 256]}  # ReLU, SB3's SAC default
  normalize: {norm_obs: true, norm_reward: true}
  learning_rate: 3.0e-4
  buffer_size: 1000000
  learning_starts: 10000
  batch_size: 512
  tau: 0.005
  gamma: 0.995
  train_freq: 1
  gradient_steps: 2
  ent_coef: auto
kinetosis:
  algo: sac
  seed: 0
  eval: {freq: 65536, episodes: 4}
  checkpoint_freq: 200000
  torch_threads: 1
  stagger_seconds: 240
  residual:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.27,lateral_jerk_max=0.38,accel_max=1.02,decel_max=1.83,planning_decel=0.68,jerk_max=0.28,regen_share=1"
    scale: 0.5
