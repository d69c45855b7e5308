# PPO on kinetosis/BusBridge-v0, 1-year storm, speed control (learning benchmark target 1).
# rl-zoo3 layout: vector size, budget, policy, normalisation and the algorithm's keyword arguments.
algo: ppo
env: kinetosis/BusBridge-v0
scenario: busbridge_1yr_speed
seed: 0
n_envs: 8
n_timesteps: 1_000_000
policy: MlpPolicy
policy_kwargs: {net_arch: {pi: [64, 64], vf: [64, 64]}, activation_fn: tanh, log_std_init: -1.0}
normalize: {norm_obs: true, norm_reward: true, clip_obs: 10.0, clip_reward: 10.0}
hyperparameters:
  learning_rate: 3.0e-4
  n_steps: 512
  batch_size: 256
  n_epochs: 10
  gamma: 0.995
  gae_lambda: 0.95
  clip_range: 0.2
  ent_coef: 0.0
eval: {freq: 100_000, episodes: 4}
checkpoint_freq: 100_000
