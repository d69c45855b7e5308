# The quickstart's PPO run (a few minutes on 2 cores): BusBridge-v0 in the 1-year storm, episodes capped at
# 120 s (the 1.5 km approach and the first few hundred metres of the floating bridge).
algo: ppo
env: kinetosis/BusBridge-v0
scenario: busbridge_1yr_speed
scenario_overrides: {max_episode_seconds: 120.0}
seed: 0
n_envs: 4
n_timesteps: 24_576
policy: MlpPolicy
policy_kwargs: {net_arch: [64, 64], activation_fn: tanh, log_std_init: -1.0}
normalize: {norm_obs: true, norm_reward: true}
hyperparameters:
  learning_rate: 3.0e-4
  n_steps: 512
  batch_size: 256
  n_epochs: 5
  gamma: 0.99
eval: {freq: 12_288, episodes: 2}
checkpoint_freq: 12_288
