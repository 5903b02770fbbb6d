# Where the critic's outputs go in the critic-taught regime with the critic bench's pick (issue 44; its
# configuration is paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml, given first):
#   snakemake -j2 --configfile paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25.yaml paper/critic_taught_mirror.yaml
# The critic-taught regime (paper/critic_taught.yaml) with every critic batch reflected by the world's exact mirror
# symmetries and a quarter of it drawn from terminal transitions: on the critic bench (figures/critic_bench/) these
# lift both critics' held-out crash AUC from 0.85 to 0.99. Both critics x 5 seeds beside its critic-free control
# (paper/scenarios/ct_bc_hold150_until200_cql1_mirror_terminal25_critic_free.yaml, figures/critic_taught_mirror/
# <control>/) and what the critic adds, paired by seed (figures/critic_taught_mirror/critic_adds.*);
# figures/verdicts.md compares it as the regime critic_taught_mirror_5_seeds.
results: results/critic_taught_mirror
figures: figures/critic_taught_mirror
regimes: []
scenarios: [ct_bc_hold150_until200_cql1_mirror_terminal25_critic_free]
