# Paper-scale configuration. Every value carries its source:
#   "paper §x.y"        stated in the paper (also listed in paper/spec.yaml, checked by validate-env)
#   "assumed: <reason>" not given by the paper; each is explained in paper/ASSUMPTIONS.md
# Other config files given with --config (or snakemake --configfile) override this one key by key.

results: results                  # assumed: output folder of the DAG (runs, parquet, recordings)
figures: figures                  # assumed: folder of the committed figures and tables
runs: results/runs                # assumed: training runs, shared by every overlay: runs/<hash>/<variant>/seed<seed>
scenarios: [competent]            # assumed: paper/scenarios/NAME.yaml run beside this config (the screening's pick)
study: screening                  # assumed: the summary of the named scenarios is a screening (or team_size)
allow_resized: false              # assumed: resized budgets are refused (tests/smoke.yaml allows its smaller ones)
regimes:                          # assumed: committed figure folders whose verdicts figures/verdicts.md compares
  - {name: literal_5_seeds, figures: figures, configuration: literal,      # configuration: its rows of figures/peer.csv
     replicates: [figures/replicates/intel-avx512-322f09f,                # the same runs on other CPUs, and the same
                  figures/replicates/amd-avx2-native-322f09f,             # config on seeds 5-9: held or moved
                  figures/replicates/seeds-5-9]}
  - {name: literal_10_seeds, figures: figures/ten_seeds}
  - {name: competent_5_seeds, figures: figures/competent, configuration: competent,
     replicates: [figures/replicates/intel-avx512-322f09f/competent, figures/replicates/amd-avx2-native-322f09f/competent]}
  - {name: learned_5_seeds, figures: figures/learned,                    # paper/learned.yaml (departs)
     replicates: [figures/replicates/intel-avx512-322f09f/learned]}
  - {name: critic_taught_5_seeds, figures: figures/critic_taught}           # paper/critic_taught.yaml (departs)
  - {name: critic_taught_mirror_5_seeds, figures: figures/critic_taught_mirror}  # paper/critic_taught_mirror.yaml
  - {name: critic_taught_mirror_n8_3_seeds,                              # paper/critic_taught_mirror_scaling.yaml
     figures: figures/scaling/critic_taught_mirror/ct_mirror_terminal25_team8}  # (N = 8 UAVs: departs)
  - {name: critic_taught_utd4_5_seeds, figures: figures/critic_taught_utd4}  # paper/critic_taught_utd4.yaml (departs)
  - {name: critic_taught_utd4_n8_3_seeds,                                # paper/critic_taught_utd4_scaling.yaml
     figures: figures/scaling/critic_taught_utd4/ct_utd4_team8}      # (N = 8 UAVs: departs)
departures: {}                    # assumed: none; an overlay lists each paper value it changes, key -> reason
variants: [attention, baseline]   # paper §4: critic with multi-head attention vs classical double Q-network
seeds: [0, 1, 2, 3, 4]            # assumed: the paper reports one run; 5 seeds give a 95% CI

env:
  world_width: 800                # paper §3.1 (px)
  world_height: 600               # paper §3.1 (px)
  n_uavs: 3                       # paper §3.1
  uav_radius: 10                  # paper §3.1 (px)
  speed_min: 5                    # paper §3.1 (px/step)
  speed_max: 30                   # paper §3.1 (px/step)
  max_speed_change: 5             # paper §3.2 (px/step per step, action range -5..5)
  max_turn_rate: 0.5235987755982988  # paper §3.1-3.2 (pi/6 rad/step)
  n_obstacles: 5                  # paper §3.1
  obstacle_radius: 20             # assumed: collision radius of public pygame UAV envs of this lineage
  target_radius: 40               # assumed: goal radius of public pygame UAV envs of this lineage
  max_steps: 300                  # paper §4.1 (step limit; reaching it is a truncation)
  start_clearance: 30             # assumed: min free gap (px) between any two bodies at reset
  target_start_distance: 250      # assumed: min distance (px) of each UAV start from the target
  coverage_cell: 40               # assumed: grid cell (px) for the exploration-range (coverage) metric
  obstacle_order: placement       # assumed: obstacles in the observation in placement order (or nearest first)
  lethal_walls: false             # assumed: walls clip the position and penalise; they do not end the episode
  # Optional, left out = world frame and gaps over the diagonal (so runs made before these keys keep their hash):
  #   observation_frame: world | heading, obstacle_gap_scale: 0 | px   (assumed, see paper/ASSUMPTIONS.md §2)
  # Departure knobs, left out = the paper's behaviour (an overlay sets one only by listing it under `departures:`,
  # paper/ASSUMPTIONS.md "Departures"; training only, every test runs under the paper's rules):
  #   on_collision: terminate | push_back; reward.proximity_coef: 0 | c (with reward.proximity_distance,
  #   reward.shaping_gamma = sac.gamma)
  reward:
    divisor: 15                   # paper §3.2 (total reward divided by 15)
    alignment_coef: 3             # paper §3.2 (3 * max(0, cos phi)^2)
    speed_coef: 2                 # paper §3.2 (2 * exp(-0.5 ((v - v_opt)/(v_max/4))^2))
    v_opt: 20                     # assumed: preferred cruise speed, two thirds of v_max
    movement_coef: 1.5            # paper §4.1 (movement reward 1.5), times v / v_max
    progress_coef: 10             # assumed: reward per v_max of distance closed on the target
    distance_coef: 1              # assumed: penalty per world diagonal of distance to the target
    completion_bonus: 200         # paper §3.2 (+200 for each UAV that reaches the target)
    task_completion_bonus: 50     # assumed: global bonus to every UAV when the mission succeeds
    formation_coef: 0.5           # assumed: peak formation-keeping reward per UAV
    formation_distance: 100       # assumed: preferred distance (px) to the nearest other UAV
    collision_penalty: 150        # paper §3.2 (-150 for each UAV that collides)
    boundary_coef: 2              # assumed: boundary penalty at the wall
    boundary_decay: 20            # assumed: e-folding distance (px) of the boundary penalty
    motion_reward: commanded      # assumed: speed and movement terms read the speed v (or the displacement)

sac:
  episodes: 300                   # paper §4.1
  batch_size: 128                 # paper §4.1
  gamma: 0.98                     # paper §4.1
  tau: 0.01                       # paper §4.1
  hidden_sizes: [256, 256]        # paper §4.1 (two hidden layers of 256)
  buffer_size: 500000             # paper §4.1
  actor_lr: 0.0003                # paper §4.1
  critic_lr: 0.0003               # paper §4.1
  warmup_steps: 500               # paper §4.1 (random exploration before training)
  alpha: 0.2                      # paper §4.1 (fixed entropy coefficient)
  reward_scale: 0.25              # paper §4.1 (reward scaling inside the TD target)
  attention_heads: 2              # paper §1, §3.3 (two-head attention)
  update_every: 1                 # assumed: T_min of Algorithm 1, env steps between update rounds
  critic_updates: 1               # assumed: K_critic of Algorithm 1
  actor_updates: 1                # assumed: K_actor of Algorithm 1
  reward_assignment: team         # assumed: every agent's TD target gets the team reward (or its own r_i)
  # Optional, left out = the paper's: n_step: 1, critic_layer_norm: false, demonstration_bc: 0,
  # demonstration_bc_until: 0, demonstration_bc_from: 0, demonstration_bc_q_filter: false, demonstration_share: 0,
  # mc_return_bound: false, demonstration_conservative: 0 (departures, as env's knobs above; alpha may also
  # depart as `auto`); actor_gradient: all | own (assumed: the paper does not say which actions Q_i is
  # differentiated through); critic_free_actor: false (a control: true drops the actor's Q term); the critic
  # designs of the critic bench (departures): critic_input: joint, critic_terminal_share: 0,
  # collision_critic: none, completion_critic: none, critic_mirror: false, critic_weight_decay: 0,
  # critic_value_bins: 0 (with critic_value_min: -10, critic_value_max: 30, read only with bins),
  # critic_ensemble: 0, critic_dropout: 0, critic_hidden_sizes: null (the critics sized by hidden_sizes); an actor
  # design (a departure): actor_candidates: 0 (with actor_candidate_weight: 1, read only with candidates).

exploration:
  pulse_prob: 0.2                 # paper §4.1 (pulse exploration probability)
  noise_std: 0.3                  # paper §4.1 (exploration noise)
  action_bias: [0.5, 0.0]         # paper §4.1 (positive speed bias 0.5), added to exploration actions
  noise_placement: after_tanh     # assumed: the exploration noise is added to the squashed action (or before)

train:
  eval_every: 20                  # paper §4.2 (evaluated every 20 episodes)
  eval_episodes: 5                # assumed: held-out env seeds per evaluation
  checkpoint_every: 10            # assumed: episodes between resumable checkpoints
  # Optional, left out = the paper's empty replay: demonstrations: 0 (a departure: scripted episodes seeded first),
  # flown with demonstration_pulse_prob: null (the training's exploration.pulse_prob; a number departs);
  # counterfactual_actions: 0 (a departure: transitions of other actions from the flown states, not flown).
  # counterfactual_horizon: 1 (a departure: each such branch flown on by the policy, H steps in all).
  # crash_window_branches: 0 (a departure: after a crash, its last steps' candidate actions flown on, not flown).

record:
  seeds: [0]                      # assumed: which training seeds get .rrd recordings
  episodes: 3                     # assumed: evaluation episodes per recording

stats:
  bootstrap_samples: 2000         # assumed: resamples for the 95% bootstrap CI
  bin_episodes: 20                # paper §4.2 (figures bin every 20 episodes)
  seed: 12345                     # assumed: seed of the bootstrap generator (deterministic figures)
