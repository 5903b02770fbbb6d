# Screening of the assumptions (issue "Do the learners learn?"): scenarios of paper/scenarios/ that each change
# only assumed values, on the baseline critic (2.5x cheaper) with 2 seeds, at the paper's 300 episodes:
#   snakemake -j2 scenarios --configfile paper/screening.yaml
# Each scenario's outputs go to results/screening/NAME/ and figures/screening/NAME/; the summary of all of
# them to figures/screening/summary.{csv,md} and summary_success.{png,svg}. Runs are shared with every other
# config (results/runs/<hash>/): literal's runs are the paper-scale baseline seeds 0-1.
results: results/screening
figures: figures/screening
variants: [baseline]
seeds: [0, 1]
record: {seeds: [0]}
regimes: []
# utd4 runs one seed (it costs about 4x a run). The sb_* scenarios vary one value of scout_best each; local_shaping,
# per_agent_shaping and local_per_agent are the steps between combo_shaping and scout_best.
scenarios: [literal, displacement, nearest, per_agent, lethal_walls, before_tanh, utd4, distance15, combo_shaping, combo_all, local_view, scout_best, sb_bonus, sb_slow, sb_progress, sb_team, sb_utd4, sb_low_progress, local_shaping, per_agent_shaping, local_per_agent, sb_far_sight, sb_walls, sb_critic2, sb_every2]
