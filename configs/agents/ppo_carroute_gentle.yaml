# PPO on kinetosis/CarRoute-v0, carroute_salter_gentle (the reward preset gentle), speed factor + steering + regen
# share, with a behaviour-cloning warm start (learning benchmark target T1-gentle). An rl-zoo3 hyperparameter file that
# `kinetosis train` reads too; rl-zoo3 ignores the kinetosis section, so it trains without the warm start:
#   kinetosis train ppo_carroute_gentle
# As ppo_carroute (see its header), except: the demonstrator is a comfort driver with other limits (regen first)
# asked of the env through the speed channel (baseline:comfort_anchored), found by a local search around the best
# T1-meeting driver of `python benchmarks/learning.py --driver-family 84` (issue 13; computed: MSDV -18.0 % against
# the comfort driver at -0.1 % time and 101 % of regen-first's energy on the 20 held-out seeds, -18.0 %, -0.1 %, 101 %
# on seeds 2000-2019 too). 131 072 demonstration steps (64 envs x 205 s, spread along the route by stagger_seconds)
# fit the policy's mean and PPO's critic over 20 epochs, then 2 DAgger rounds (the clone drives 131 072 steps, the
# demonstrator labels them, the policy is refitted on all). The run is evaluated before its first PPO step, so best/
# is the clone unless PPO beats it. Then a gentle fine-tune: log_std_init -4 (sigma 0.018 of the action; at -2 the
# noise alone cost a clone a third of its return, since a step's noise on the factor is a jerk the occupants feel)
# and learning rate 5e-5, evaluated every 65 536 steps. Measured: README, learning benchmark, T1-gentle.
kinetosis/CarRoute-v0:
  env_kwargs: {scenario: carroute_salter_gentle}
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
