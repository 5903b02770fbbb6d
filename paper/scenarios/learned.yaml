# The learned regime (issue "Beyond the paper"): the fewest departures found under which SAC's held-out success
# passes 90% at the paper's 300 episodes (paper/REPLICATION.md, "Where SAC learns the task"). Over config.yaml it
# is the competent configuration (its base, paper/bases/competent.yaml) plus
# the actor-gradient assumption `own` and two departures: 400 scripted demonstration episodes in the replay and
# a behaviour-cloning term of weight 10 on them in the actor loss. 200 demonstrations reach 84%, weight 1 on 200
# 64%, 200 demonstrations without the term 39% (figures/departures/summary.md). Both critics x 5 seeds, judged
# under the paper's episode rules:
#   snakemake -j2 --configfile paper/scenarios/learned.yaml paper/learned.yaml
extends: ../bases/competent
sac: {actor_gradient: own, demonstration_bc: 10}
train: {demonstrations: 400}
departures:
  train.demonstrations: "successful, collision-free transitions in the replay from the start, which 300 episodes of exploration rarely find"
  sac.demonstration_bc: "the critic alone does not teach the actor to leave the straight line; the demonstrated actions do"
