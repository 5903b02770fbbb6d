# scout_best with 4 critic and 4 actor updates per env step (assumed K_critic = K_actor = 4): a run of 300
# episodes holds only about 6000 env steps, so each transition is learnt from 4 times as often.
extends: ../bases/competent
sac: {critic_updates: 4, actor_updates: 4}
