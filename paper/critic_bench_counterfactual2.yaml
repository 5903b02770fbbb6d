# The critic bench's argmax read with 2 counterfactual transitions beside each flown one of the training data
# (figures/critic_bench/argmax_counterfactual2/): the coverage train.counterfactual_actions gives SAC's replay, on
# the bench's fixed behaviour, its own next action as a'. Does a fitted Q then order the crashing UAV's candidates?
# A bench configuration only: train.counterfactual_actions is a departure (ASSUMPTIONS.md), off in the paper's DAG.
train:
  counterfactual_actions: 2
