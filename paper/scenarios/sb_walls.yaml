# scout_best with a five times stronger boundary penalty (assumed boundary_coef 2 -> 10): the competent
# policies still ride the top wall in some episodes (Fig. 1 of figures/competent/).
extends: ../bases/competent
env:
  reward: {boundary_coef: 10}
