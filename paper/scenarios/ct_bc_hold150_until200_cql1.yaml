# ct_bc_hold150_until200 with CQL's conservative gap (weight 1) on the demonstrated states in the critic loss: after
# the cloning stops, the critic keeps rating the demonstrated actions above the policy's own there. Both critics: one
# of the two best critic-taught rows (the other, four critic steps per env step, costs four times as much).
extends: ct_bc_hold150_until200
sac: {demonstration_conservative: 1}
departures:
  sac.demonstration_conservative: "once the cloning stops the critic-taught policy forgets the demonstrations; the gap keeps what they show in the critic"
variants: [attention, baseline]
