# The exploration noise goes on the policy's Gaussian sample before the tanh, so noisy actions stay inside
# (-1, 1) instead of piling up at the bounds.
exploration: {noise_placement: before_tanh}
