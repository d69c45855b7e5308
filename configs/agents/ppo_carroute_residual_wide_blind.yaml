# PPO on kinetosis/CarRoute-v0, carroute_salter_wide (carroute_salter with the speed channel's floor at 0.5; the
# scenario's reward preset, balanced), speed factor + steering + regen share, as a residual on a comfort driver
# (learning benchmark target T1-wide-blind):
#   kinetosis train ppo_carroute_residual_wide_blind
# ppo_carroute_residual_wide with another driver under it: the one `python benchmarks/learning.py --search-driver
# --search-routes salter_circuit choice_rough_shortcut` chose for T1's criteria on this scenario and T2's on those
# two routes (seeds 2000-2007), so that T2's own routes (choice_short_curvy, choice_long_smooth) are unseen by both
# the driver and the policy. rl-zoo3 ignores the kinetosis section, so it would train a plain policy from this file
# (whose actions mean something else). Measured: README, learning benchmark, T1-wide-blind.
kinetosis/CarRoute-v0:
  env_kwargs: {scenario: carroute_salter_wide}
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
  residual:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.587,lateral_jerk_max=0.376,accel_max=0.871,decel_max=1.303,planning_decel=0.788,jerk_max=0.232,regen_share=1"
    scale: 0.5
