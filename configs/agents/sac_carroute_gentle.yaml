# SAC on kinetosis/CarRoute-v0, carroute_salter_gentle (the reward preset gentle), speed factor + steering + regen
# share, with the behaviour-cloning warm start of ppo_carroute_gentle (learning benchmark target T1-gentle):
#   kinetosis train sac_carroute_gentle
# As sac_carroute (see its header), except the scenario and the warm start: the same demonstrator, demonstration and
# DAgger rounds as ppo_carroute_gentle (see its header); imitation fits the actor's squashed mean, not the critics,
# so SAC's first updates start from random Q-functions (the run is evaluated before its first step, so best/ is the
# clone unless SAC beats it). 200 000 steps: SAC runs at about 550 env-steps/s here (sac_carroute's row in the
# README's learning table), so three seeds fit beside each other in the benchmark's half hour.
kinetosis/CarRoute-v0:
  env_kwargs: {scenario: carroute_salter_gentle}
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
  imitate:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.27,lateral_jerk_max=0.38,accel_max=1.02,decel_max=1.83,planning_decel=0.68,jerk_max=0.28,regen_share=1"
    timesteps: 131072
    epochs: 20
    rounds: 2
