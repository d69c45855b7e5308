# SAC on kinetosis/CarRoute-v0, carroute_salter_wide (carroute_salter with the speed channel's floor at 0.5; the
# scenario's reward preset, balanced), speed factor + steering + regen share, as a residual on the comfort driver
# of ppo_carroute_residual_wide_blind (learning benchmark target T1-wide-blind):
#   kinetosis train sac_carroute_residual_wide_blind
# sac_carroute_residual on that driver, with SAC's entropy coefficient starting at 0.01 instead of SB3's 1 and a
# target entropy of -1.5 per action dimension (SB3's default: -1): from SB3's alpha = 1 the residual SAC runs of
# T1-residual never beat their step-0 policy (as we read it, the entropy bonus outweighs this reward's small
# differences); from 0.01 every seed passes its driver within 0.2 M steps. Also 0.3 M steps instead of 0.2 M,
# evaluations every 32,768 steps (it is unstable past its best, so best/ matters) and no staggered start.
# rl-zoo3 ignores the kinetosis section, so it would train a plain policy from this file.
# Measured: README, learning benchmark, T1-wide-blind.
kinetosis/CarRoute-v0:
  env_kwargs: {scenario: carroute_salter_wide}
  n_envs: 64
  n_timesteps: 300000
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
  ent_coef: auto_0.01
  target_entropy: -4.5
kinetosis:
  algo: sac
  seed: 0
  eval: {freq: 32768, episodes: 4}
  checkpoint_freq: 200000
  torch_threads: 1
  stagger_seconds: 0
  residual:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.587,lateral_jerk_max=0.376,accel_max=0.871,decel_max=1.303,planning_decel=0.788,jerk_max=0.232,regen_share=1"
    scale: 0.5
