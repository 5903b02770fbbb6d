# The critic-taught regime (ct_bc_hold150_until200_cql1) with the critic bench's pick (issue 44): every critic batch
# reflected by the world's exact mirror symmetries and a quarter of it drawn from terminal transitions. On the bench
# (figures/critic_bench/) these two lift the baseline critic's held-out crash AUC from 0.85 to 0.99 on a fixed
# behaviour's data; here they are asked whether SAC's own critic, fitted so, teaches the policy to fly.
extends: ct_bc_hold150_until200_cql1
sac: {critic_mirror: true, critic_terminal_share: 0.25}
departures:
  sac.critic_mirror: "the critic memorises training layouts; the world's exact reflections give it four times as many"
  sac.critic_terminal_share: "a crash is 6% of the transitions and sets Q's spread; the critic sees it four times as often"
