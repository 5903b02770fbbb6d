# Assumption (no departure: the paper does not say): the actor loss differentiates Q_i through agent i's own
# action only, the other agents' actions detached (MADDPG/MAAC style), instead of through every agent's.
extends: ../bases/competent
sac: {actor_gradient: own}
