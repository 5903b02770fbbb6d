# What the paper states, as data: every value of the paper that config.yaml carries, keyed by its config path.
# `python -m replication validate-env` compares each entry with the merged config and, for env.* keys, with the
# live environment (EnvParams / RewardParams), and fails naming the key, both values and the section.
# Values here are the paper's, transcribed once; config.yaml tags each of these keys "paper §x".
# A list index in a key ("exploration.action_bias[0]") names one element of a list-valued config key.
# `resizable: true` marks a size or budget (episodes, steps, batch, network, buffer, cadence) that a reduced run such
# as tests/smoke.yaml shrinks on purpose; `validate-env --allow-resized` reports those differences instead of failing.
# `subset: true` marks a list of which a config may run a part (a screening of one critic changes no paper value).
# `scope` says what a departure from the value changes. `world`: the test itself (the held-out episodes, the
# reference controllers and the recordings fly at the config's value, e.g. a team of 8). `training`: only how the
# learners train or are measured while training; the test puts the paper's value back (replication.spec.judged).

# §3.1: the world and the UAVs
env.world_width: {value: 800, section: "§3.1", scope: world, note: "world width in px"}
env.world_height: {value: 600, section: "§3.1", scope: world, note: "world height in px"}
env.n_uavs: {value: 3, section: "§3.1", scope: world, note: "number of UAVs"}
env.uav_radius: {value: 10, section: "§3.1", scope: world, note: "UAV radius in px"}
env.speed_min: {value: 5, section: "§3.1", scope: world, note: "lowest speed, px/step"}
env.speed_max: {value: 30, section: "§3.1", scope: world, note: "highest speed, px/step"}
env.max_turn_rate: {value: 0.5235987755982988, section: "§3.1", scope: world, note: "pi/6 rad/step (also the action range of §3.2)"}
env.n_obstacles: {value: 5, section: "§3.1", scope: world, note: "random circular obstacles"}

# §3.2: the action range and the reward function
env.max_speed_change: {value: 5, section: "§3.2", scope: world, note: "speed-change action range -5..5 px/step"}
env.reward.divisor: {value: 15, section: "§3.2", scope: training, note: "total reward divided by this"}
env.reward.alignment_coef: {value: 3, section: "§3.2", scope: training, note: "coefficient of max(0, cos phi)^2"}
env.reward.speed_coef: {value: 2, section: "§3.2", scope: training, note: "coefficient of the Gaussian speed-matching term"}
env.reward.completion_bonus: {value: 200, section: "§3.2", scope: training, note: "per UAV that reaches the target"}
env.reward.collision_penalty: {value: 150, section: "§3.2", scope: training, note: "per UAV that collides (subtracted)"}

# §4.1: training parameters
env.max_steps: {value: 300, section: "§4.1", scope: world, note: "step limit of an episode", resizable: true}
env.reward.movement_coef: {value: 1.5, section: "§4.1", scope: training, note: "movement reward"}
sac.episodes: {value: 300, section: "§4.1", scope: training, note: "training episodes", resizable: true}
sac.batch_size: {value: 128, section: "§4.1", scope: training, note: "minibatch size", resizable: true}
sac.gamma: {value: 0.98, section: "§4.1", scope: training, note: "discount factor"}
sac.tau: {value: 0.01, section: "§4.1", scope: training, note: "soft target update coefficient"}
sac.hidden_sizes: {value: [256, 256], section: "§4.1", scope: training, note: "two hidden layers of 256 units", resizable: true}
sac.buffer_size: {value: 500000, section: "§4.1", scope: training, note: "replay capacity in transitions", resizable: true}
sac.actor_lr: {value: 0.0003, section: "§4.1", scope: training, note: "actor learning rate"}
sac.critic_lr: {value: 0.0003, section: "§4.1", scope: training, note: "critic learning rate"}
sac.warmup_steps: {value: 500, section: "§4.1", scope: training, note: "random exploration steps before training", resizable: true}
sac.alpha: {value: 0.2, section: "§4.1", scope: training, note: "entropy coefficient (fixed)"}
sac.reward_scale: {value: 0.25, section: "§4.1", scope: training, note: "reward scaling"}
exploration.pulse_prob: {value: 0.2, section: "§4.1", scope: training, note: "pulse exploration probability"}
exploration.noise_std: {value: 0.3, section: "§4.1", scope: training, note: "exploration noise"}
"exploration.action_bias[0]": {value: 0.5, section: "§4.1", scope: training, note: "positive speed bias (speed component of the bias)"}

# §1 and §4: the two compared critics
sac.attention_heads: {value: 2, section: "§1", scope: training, note: "two-head attention in the critic"}
variants: {value: [attention, baseline], section: "§4", scope: training, note: "critic with multi-head attention vs double Q-network", subset: true}

# §4.2: evaluation and plotting cadence
train.eval_every: {value: 20, section: "§4.2", scope: training, note: "evaluated every 20 episodes", resizable: true}
stats.bin_episodes: {value: 20, section: "§4.2", scope: training, note: "curves reported per 20 episodes", resizable: true}

# Behaviours the paper rules out, each a departure knob whose default is the paper's (optional: a config that
# leaves the key out has the paper's value). An overlay changes one only by naming it under `departures:`.
sac.n_step: {value: 1, section: "§3.4", scope: training, note: "one-step TD target of Algorithm 1", optional: true}
env.on_collision: {value: terminate, section: "§3.2", scope: training, note: "a collision ends the episode (termination condition T)", optional: true}
env.reward.proximity_coef: {value: 0, section: "§3.2", scope: training, note: "the reward has no proximity shaping term", optional: true}
sac.critic_layer_norm: {value: false, section: "§4.1", scope: training, note: "the critics are plain 2 x 256 MLPs", optional: true}
train.demonstrations: {value: 0, section: "§3.4", scope: training, note: "Algorithm 1 starts from an empty replay buffer (no demonstrations)", optional: true}
train.demonstration_pulse_prob: {value: null, section: "§4.1", scope: training, note: "one pulse probability for every flight of training", optional: true}
train.counterfactual_actions: {value: 0, section: "§3.4", scope: training, note: "Algorithm 1's replay holds the flown transitions only", optional: true}
train.counterfactual_horizon: {value: 1, section: "§3.4", scope: training, note: "Algorithm 1's replay holds the flown transitions only", optional: true}
train.crash_window_branches: {value: 0, section: "§3.4", scope: training, note: "Algorithm 1's replay holds the flown transitions only", optional: true}
sac.demonstration_bc: {value: 0, section: "§3.4", scope: training, note: "the actor loss is SAC's alone (no behaviour-cloning term)", optional: true}
sac.demonstration_bc_until: {value: 0, section: "§3.4", scope: training, note: "no behaviour-cloning weight to anneal", optional: true}
sac.demonstration_bc_from: {value: 0, section: "§3.4", scope: training, note: "no behaviour-cloning weight to hold", optional: true}
sac.demonstration_bc_q_filter: {value: false, section: "§3.4", scope: training, note: "no behaviour-cloning term to filter", optional: true}
sac.demonstration_share: {value: 0, section: "§3.4", scope: training, note: "one replay buffer, sampled uniformly", optional: true}
sac.mc_return_bound: {value: false, section: "§3.4", scope: training, note: "the critic's target is the TD target alone", optional: true}
sac.demonstration_conservative: {value: 0, section: "§3.4", scope: training, note: "the critic's loss is the TD error alone", optional: true}
sac.critic_input: {value: joint, section: "§4", scope: training, note: "the baseline is a classical double Q-network: one MLP on all inputs", optional: true}
sac.critic_terminal_share: {value: 0, section: "§3.4", scope: training, note: "critic batches are drawn uniformly from the replay", optional: true}
sac.collision_critic: {value: none, section: "§3.4", scope: training, note: "one critic pair fits the whole reward", optional: true}
sac.completion_critic: {value: none, section: "§3.4", scope: training, note: "one critic pair fits the whole reward", optional: true}
sac.critic_mirror: {value: false, section: "§3.4", scope: training, note: "the critic learns from the transitions as flown", optional: true}
sac.critic_weight_decay: {value: 0, section: "§4.1", scope: training, note: "the critic's optimiser has no weight decay", optional: true}
sac.critic_value_bins: {value: 0, section: "§4.1", scope: training, note: "Q is regressed by MSE (no histogram)", optional: true}
sac.critic_value_min: {value: -10, section: "§4.1", scope: training, note: "read only with critic_value_bins > 0", optional: true}
sac.critic_value_max: {value: 30, section: "§4.1", scope: training, note: "read only with critic_value_bins > 0", optional: true}
sac.critic_ensemble: {value: 0, section: "§4.1", scope: training, note: "a twin critic (double Q), no larger ensemble", optional: true}
sac.critic_dropout: {value: 0, section: "§4.1", scope: training, note: "the critics are plain MLPs without dropout", optional: true}
sac.critic_hidden_sizes: {value: null, section: "§4.1", scope: training, note: "one size, sac.hidden_sizes, for the actor and the critics", optional: true}
sac.actor_candidates: {value: 0, section: "§3.4", scope: training, note: "the actor follows Q's gradient alone", optional: true}
sac.actor_candidate_weight: {value: 1, section: "§3.4", scope: training, note: "read only with actor_candidates > 0", optional: true}
