# PPO on kinetosis/CarRoute-v0, carroute_salter (the scenario's reward preset, balanced), speed factor + steering +
# regen share, as a residual on a comfort driver (learning benchmark target T1-residual):
#   kinetosis train ppo_carroute_residual
# The env receives clip(u + 0.5 a, -1, 1): u is the action of the driver below (the one ppo_carroute_dagger clones,
# searched at gentle's prices; kinetosis.agents.residual), a the policy's. The action network starts at zero, so the
# run starts as that driver on every route, and log_std_init -3 (std 0.05, 0.025 in action units) explores around
# it. No imitation phase: the driver's actions are not learnt, only the corrections to them. rl-zoo3 ignores the
# kinetosis section, so it would train a plain policy from this file (whose actions mean something else).
# Measured: README, learning benchmark, T1-residual.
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
  residual:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.27,lateral_jerk_max=0.38,accel_max=1.02,decel_max=1.83,planning_decel=0.68,jerk_max=0.28,regen_share=1"
    scale: 0.5
