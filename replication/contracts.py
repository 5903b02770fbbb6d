"""The run-file contracts (DESIGN §6): what a training run writes and what the analysis reads.

One home for these facts: the env labels episode ends with :data:`OUTCOMES`, ``learn.train`` writes the
columns below, and ``analysis.aggregate`` checks run files against them. Plain data, no imports: every
layer may read it.
"""

RUNNING = "running"  # the env's outcome while an episode goes on
OUTCOMES = ("success", "collision_obstacle", "collision_uav", "timeout")  # how an episode ends
COLLISIONS = ("collision_obstacle", "collision_uav")
TERMINAL = ("success", *COLLISIONS)  # outcomes that terminate; a timeout truncates

# The files of one run directory ({results}/runs/{variant}/seed{seed}/).
EPISODES_FILE = "episodes.csv"
EVAL_FILE = "eval.csv"
PROVENANCE_FILE = "provenance.json"
MODEL_FILE = "model.pt"

# episodes.csv: one row per training episode.
EPISODE_COLUMNS = [
    "variant",
    "seed",
    "episode",
    "return",
    "steps",
    "outcome",
    "success",
    "env_steps_total",
    "coverage",
    "critic_loss",
    "actor_loss",
    "attention_entropy",
]
# eval.csv: one row per evaluation on the fixed held-out env seeds.
EVAL_COLUMNS = ["variant", "seed", "episode", "return", "steps", "success_rate", "coverage"]
# provenance.json: the fields the analysis reads (the file holds more: versions, CPU, git state).
PROVENANCE_FIELDS = ("variant", "seed", "wall_seconds", "update_rounds", "env_steps", "episodes")
