# ct_bc_hold150_until200 with the actor's Q term off: its control (after episode 200 only the entropy term is left).
extends: ct_bc_hold150_until200
sac: {critic_free_actor: true}
