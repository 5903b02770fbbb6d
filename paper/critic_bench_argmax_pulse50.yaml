# The critic bench's argmax read on data flown with half the actions drawn uniformly (figures/critic_bench/
# argmax_pulse50/): does wider coverage of the crashing UAV's action box let a fitted Q order its candidates?
# A bench dataset only, never trained on: exploration.pulse_prob 0.5 instead of the paper's 0.2 (§4.1).
exploration:
  pulse_prob: 0.5
