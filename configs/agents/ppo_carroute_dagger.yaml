# PPO on kinetosis/CarRoute-v0, carroute_salter (the scenario's reward preset, balanced), speed factor + steering +
# regen share, from a DAgger clone of a comfort driver (learning benchmark target T1-dagger). An rl-zoo3
# hyperparameter file that `kinetosis train` reads too; rl-zoo3 ignores the kinetosis section, so it trains without
# the warm start:
#   kinetosis train ppo_carroute_dagger
# ppo_carroute_gentle (see its header: demonstrator, demonstration, DAgger rounds, fine-tune) on T1's own scenario:
# the demonstrator was searched at gentle's prices, but T1's criteria (MSDV, time, regen) do not depend on the
# reward, and its drive is the same here. Only the return that PPO climbs and that picks best/ is balanced's, which
# prices the MSDV half as high. Measured: README, learning benchmark, T1-dagger.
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
