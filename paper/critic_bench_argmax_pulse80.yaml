# The critic bench's argmax read on data flown with four fifths of the actions drawn uniformly (figures/critic_bench/
# argmax_pulse80/): does wider coverage of the crashing UAV's action box let a fitted Q order its candidates?
# A bench dataset only, never trained on: exploration.pulse_prob 0.8 instead of the paper's 0.2 (§4.1).
exploration:
  pulse_prob: 0.8
