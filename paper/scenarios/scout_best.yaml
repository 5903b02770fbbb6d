# The best combination of a first one-seed exploration (baseline seeds 0-1 here: 0.312, 0.278 held-out): the
# observation in the UAV's frame with nearest-first obstacles and gaps over 100 px, motion rewards on displacement,
# a stronger distance penalty (15) and progress reward (60), no formation term, each agent's own reward r_i, and
# noise before the tanh.
extends: ../bases/competent
variants: [attention, baseline]
