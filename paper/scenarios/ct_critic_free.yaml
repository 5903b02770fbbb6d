# The learned regime (over competent) with the actor's Q term off: the control of what its critic teaches.
extends: learned
sac: {critic_free_actor: true}
