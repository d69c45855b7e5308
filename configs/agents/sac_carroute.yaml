# SAC on kinetosis/CarRoute-v0, salter_provocation, speed + steering + regen share (learning benchmark target 2).
algo: sac
env: kinetosis/CarRoute-v0
scenario: carroute_salter
seed: 0
n_envs: 4
n_timesteps: 500_000
policy: MlpPolicy
policy_kwargs: {net_arch: [256, 256], activation_fn: relu}
normalize: {norm_obs: true, norm_reward: true}
hyperparameters:
  learning_rate: 3.0e-4
  buffer_size: 300_000
  learning_starts: 5_000
  batch_size: 256
  tau: 0.005
  gamma: 0.99
  train_freq: 1
  gradient_steps: 1
  ent_coef: auto
eval: {freq: 50_000, episodes: 4}
checkpoint_freq: 50_000
