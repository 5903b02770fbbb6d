# ct_bc_hold150_until200_cql1_mirror_terminal25 with the actor's Q term off: its control (the critic, mirrored and
# a quarter terminal, still trains; after episode 200 nothing of it reaches the actor).
extends: ct_bc_hold150_until200_cql1_mirror_terminal25
sac: {critic_free_actor: true}
