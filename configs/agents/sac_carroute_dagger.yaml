# SAC on kinetosis/CarRoute-v0, carroute_salter (balanced), speed factor + steering + regen share, from the DAgger
# clone of ppo_carroute_dagger (learning benchmark target T1-dagger):
#   kinetosis train sac_carroute_dagger
# sac_carroute_gentle (see its header) on T1's own scenario, as ppo_carroute_dagger is ppo_carroute_gentle there.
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
  imitate:
    controller: "baseline:comfort_anchored:lateral_accel_max=1.27,lateral_jerk_max=0.38,accel_max=1.02,decel_max=1.83,planning_decel=0.68,jerk_max=0.28,regen_share=1"
    timesteps: 131072
    epochs: 20
    rounds: 2
