# ct_sym50_ln_bc_until150 with the actor's Q term off: its control.
extends: ct_sym50_ln_bc_until150
sac: {critic_free_actor: true}
