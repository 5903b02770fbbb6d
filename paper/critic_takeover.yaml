# Screening of the critic taking over from the demonstrations (issue 28): where the learned regime flies, its
# behaviour-cloning term does the flying. Each scenario (paper/scenarios/ct_*.yaml, over the competent
# configuration, each naming everything it adds to it) lets SAC's own critic take over, with a critic-free control
# (sac.critic_free_actor: the actor's Q term off) beside each row that clones; baseline critic x 2 seeds, the
# paper's 300 episodes:
#   snakemake -j2 scenarios --configfile paper/scenarios/competent.yaml paper/critic_takeover.yaml
# The main config is competent (given first); `learned` is the learned regime itself, its runs shared with the
# departures screening's row and figures/learned/. Outputs: results/critic_takeover/NAME/,
# figures/critic_takeover/NAME/ and the summary figures/critic_takeover/summary.{csv,md}. Every held-out test,
# reference and claim runs under the paper's episode rules.
results: results/critic_takeover
figures: figures/critic_takeover
variants: [baseline]
seeds: [0, 1]
record: {seeds: [0]}
regimes: []
# The learned regime and its control; the cloning weight annealed to 0 by episode 150 (the last half is SAC's
# own); Nair et al.'s Q filter (the critic decides what to clone), alone and annealed; RLPD's symmetric sampling
# (half of every batch from the demonstrations, LayerNorm critics) with annealed cloning. The same without cloning
# (ct_sym50_ln) is a scenario file outside this list: 0.41 held-out on 2 baseline seeds in a first run here.
# Then, from the soft-return measurement (the critic's Q barely tells a crash from a success), the annealed row with
# what sharpens a critic: 5-step returns, a ten times smaller alpha, four LayerNorm-ed critic steps per env step.
# The two best rows of the first ten (ct_q_filter, ct_q_filter_until150) also train the attention critic.
# Then the critic's target floored at the realised return (MCAC), for the crash it cannot tell from a success. The
# rows that only sharpen the critic share ct_bc_until150_critic_free as their control: without the Q term nothing
# of the critic reaches the actor, so the control's policy is the same whatever the critic's target. Then the
# cloning weight held at 10 to episode 150 and annealed to 0 by 200 (annealed from the start, the clone never forms),
# with its control, and the same with MCAC's floor (its control is the held row's: nothing of the critic reaches a
# critic-free actor). Then the held row with four LayerNorm-ed critic steps per env step (the best annealed row's
# sharpening); and CQL's conservative gap on the demonstrated states, held-then-annealed and with no cloning term
# at all (its own control beside it). Then, since every critic-taught row over-rates crash courses, the held row with
# 10-step returns. Two scenario files outside this list put the team reward back in every TD target (config.yaml's
# assumption) on the held row and on ct_cql1 (ct_bc_hold150_until200_team, ct_cql1_team): 0.285 and 0.415 held-out on
# 2 baseline seeds in a first run here, against 0.505 and 0.524 with each agent's own reward.
scenarios: [competent, learned, ct_critic_free, ct_bc_until150, ct_bc_until150_critic_free, ct_q_filter,
  ct_q_filter_critic_free, ct_q_filter_until150, ct_sym50_ln_bc_until150,
  ct_sym50_ln_bc_until150_critic_free, ct_bc_until150_n5, ct_bc_until150_alpha002, ct_bc_until150_utd4_ln,
  ct_bc_until150_mc, ct_bc_hold150_until200, ct_bc_hold150_until200_critic_free,
  ct_bc_hold150_until200_mc, ct_bc_hold150_until200_utd4_ln, ct_bc_hold150_until200_cql1, ct_cql1,
  ct_cql1_critic_free, ct_bc_hold150_until200_n10]
