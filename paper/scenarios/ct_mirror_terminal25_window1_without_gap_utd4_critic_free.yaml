# ct_mirror_terminal25_window1_without_gap_utd4 with the actor's Q term off: its control (the critic, four steps per
# actor step beside the window branches, still trains; after episode 200 nothing of it reaches the actor).
extends: ct_mirror_terminal25_window1_without_gap_utd4
sac: {critic_free_actor: true}
