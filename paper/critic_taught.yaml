# Where the critic's outputs go in the critic-taught regime (issue 28; its configuration is
# paper/scenarios/ct_bc_hold150_until200_cql1.yaml, given first):
#   snakemake -j2 --configfile paper/scenarios/ct_bc_hold150_until200_cql1.yaml paper/critic_taught.yaml
# The best critic-taught row of the critic-takeover screening that both critics can afford: the learned regime's
# cloning weight held at 10 to episode 150 and lowered to 0 by episode 200, with CQL's conservative gap on the
# demonstrated states in the critic loss, so the last third of training is SAC's own and what the demonstrations
# show reaches the actor only through the critic. It does not reach issue 28's 85% target (figures/critic_taught/).
# Both critics x 5 seeds under the paper's episode rules, beside its critic-free control
# (paper/scenarios/ct_bc_hold150_until200_cql1_critic_free.yaml, figures/critic_taught/<control>/) and what the
# critic adds, paired by seed (figures/critic_taught/critic_adds.*); figures/verdicts.md compares it as the regime
# critic_taught_5_seeds. Runs are shared (results/runs/<hash>/): seeds 0-1 are the screening's row.
results: results/critic_taught
figures: figures/critic_taught
regimes: []
scenarios: [ct_bc_hold150_until200_cql1_critic_free]
