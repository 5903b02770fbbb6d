# ct_bc_hold150_until200_cql1 with the actor's Q term off: the control of the critic-taught regime (after episode
# 200 only the entropy term is left in the actor's loss; the critic, CQL's gap included, still trains).
extends: ct_bc_hold150_until200_cql1
sac: {critic_free_actor: true}
