# The quickstart's PPO run (under a minute on 2 cores): BusBridge-v0 in the 1-year storm, episodes capped at
# 120 s (the 1.5 km approach and the first few hundred metres of the floating bridge).
# An rl-zoo3 hyperparameter file that `kinetosis train` reads too (format: kinetosis.agents.sb3's docstring); rl-zoo3
# ignores the kinetosis section, so it trains without the warm start.
# 16 native envs and 256-step rollouts give 12 updates of 4096 transitions in 49 152 steps. The run starts from a
# DAgger clone of the comfort driver asked through the speed channel (baseline:comfort_anchored: 16 384 demonstration
# steps, 20 epochs, 2 DAgger rounds of 16 384 steps), since from scratch this budget does not resolve the reward's
# slope: the untrained policy (action 0, 0.85 of the driver's target speed) covers 85 % of the speed-limit driver's
# distance in 120 s and the run ended at 86 % (return -0.026 on 8 held-out episodes), while the reward's best
# constant action is a = +0.6 (94 %, -0.022). The clone drives 99.5 % at return -0.054 (its demonstrator 99.7 %,
# -0.053); PPO at learning rate 3e-4 then reached 96.8, 97.9 and 98.3 % of the distance at returns -0.020, -0.018
# and -0.020 for training seeds 0, 1 and 2 (computed: 8 held-out episodes, seeds 1000-1007; the speed-limit driver
# -0.106). At learning rate 1e-3 two of three seeds drove 97-98 % but returned less than the speed-limit driver.
kinetosis/BusBridge-v0:
  env_kwargs: {scenario: busbridge_1yr_speed, max_episode_seconds: 120.0}
  n_envs: 16
  n_timesteps: 49152
  policy: MlpPolicy
  policy_kwargs: {net_arch: [64, 64], log_std_init: -1.0}  # tanh, SB3's PPO default
  normalize: {norm_obs: true, norm_reward: true}
  learning_rate: 3.0e-4
  n_steps: 256
  batch_size: 1024
  n_epochs: 10
  gamma: 0.99
kinetosis:
  algo: ppo
  seed: 0
  eval: {freq: 24576, episodes: 2}
  checkpoint_freq: 24576
  torch_threads: 1
  imitate: {controller: "baseline:comfort_anchored", timesteps: 16384, epochs: 20, rounds: 2}
