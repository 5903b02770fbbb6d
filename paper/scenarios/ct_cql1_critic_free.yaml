# ct_cql1 with a critic-free actor (sac.critic_free_actor): its control. Nothing of the critic, and so nothing of
# the demonstrations, reaches the actor.
extends: ct_cql1
sac: {critic_free_actor: true}
