# The competent configuration: the screening's best scenario on the Intel host (scout_best; on the plateau under
# the numeric profile: figures/screening/summary.md), the one in which the paper's claims are checked a second
# time (figures/competent/). It reaches about 30% held-out success at 300 episodes, not the 60% target: see
# paper/REPLICATION.md, "Do the learners learn?".
# Only assumed values move (paper/ASSUMPTIONS.md): the observation in the UAV's heading frame, obstacles
# nearest first with gaps over 100 px; speed and movement rewards on the distance moved; a distance penalty of
# 15 and a progress reward of 60; no formation term; each agent's own reward r_i in its TD target; the
# exploration noise before the tanh. Same values as scout_best, so their runs are shared.
extends: ../bases/competent
