# scout_best with the team reward in every TD target (sac.reward_assignment back to team): per_agent alone
# hurt the literal config, so this checks whether it helps inside scout_best.
extends: ../bases/competent
sac: {reward_assignment: team}
