# The competent configuration with five times the paper's training budget (1500 episodes instead of 300):
# the fallback of paper/REPLICATION.md, "Do the learners learn?", for when no configuration reaches the 60%
# target at 300 episodes. It answers how many episodes SAC needs here to fly better than the straight
# controller. The episode count is a paper value (§4.1), so the budget is listed as a departure; nothing else moves.
#   snakemake -j2 scenarios --configfile paper/long_budget.yaml
# Outputs: figures/long_budget/competent/ (figures, table, claims) and figures/long_budget/summary.{csv,md}
# (its column "training passes straight"); aggregates under results/long_budget/. 2 seeds per variant.
results: results/long_budget
figures: figures/long_budget
seeds: [0, 1]
regimes: []
scenarios: [competent]
sac:
  episodes: 1500
departures:
  sac.episodes: "five times the paper's budget: how many episodes SAC needs here to fly better than straight"
