# ct_bc_until150 with the actor's Q term off: its control (after episode 150 only the entropy term is left).
extends: ct_bc_until150
sac: {critic_free_actor: true}
