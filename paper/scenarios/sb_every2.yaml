# scout_best with an update round every second env step (assumed T_min 1 -> 2): half the updates per
# transition, the other side of sb_utd4, whose training success rose and then fell back.
extends: ../bases/competent
sac: {update_every: 2}
