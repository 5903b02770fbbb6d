# The critic bench's argmax read with 2 counterfactual branches off each flown step of the training data, each
# flown on by the behaviour for up to 20 steps in all (figures/critic_bench/argmax_branch20/): one step not flown
# (critic_bench_counterfactual2.yaml) leads to a state no transition starts from, whose value the critic can only
# guess; a branch flown on shows it. Does a fitted Q then order the crashing UAV's candidates?
# A bench configuration only: both train keys are departures (ASSUMPTIONS.md), off in the paper's DAG.
train:
  counterfactual_actions: 2
  counterfactual_horizon: 20
