# own_gradient exploring as SAC does, by sampling its own policy: no pulses of uniform actions and no added noise
# (the paper's pulse probability 0.2 and noise 0.3 set to 0). A pulse turns a UAV at random near an obstacle, so
# most training crashes are the noise's, not the policy's.
extends: ../bases/competent
sac: {actor_gradient: own}
exploration: {pulse_prob: 0, noise_std: 0}
departures:
  exploration.pulse_prob: "SAC explores through its own entropy; uniform pulses near obstacles crash UAVs the policy would steer clear"
  exploration.noise_std: "the same: the policy's own Gaussian is SAC's exploration"
