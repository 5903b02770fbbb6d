# scout_best with two critic updates per actor update (assumed K_critic 1 -> 2): the critic, which has to
# learn where crashes come from, gets twice the steps, the actor keeps its pace (sb_utd4 sped both up and
# then fell back).
extends: ../bases/competent
sac: {critic_updates: 2}
