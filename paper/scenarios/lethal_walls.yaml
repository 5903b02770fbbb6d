# Touching a wall ends the episode as a collision (-150), instead of clipping the position.
env: {lethal_walls: true}
