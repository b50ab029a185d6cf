# Robustness to model mismatch for the lmi_prism design: the plant's leg mass is drawn uniformly within
# +/-10 % of the 5 kg the reference and the controller assume; 200 Monte Carlo runs of 20 steps on the
# multi-step Acrobot gait (same seed, hence the same masses, as the other designs' studies).
name: mass_mismatch_lmi_prism
description: 10 % leg-mass mismatch, Monte Carlo (200 runs), lmi_prism design, multi-step gait.
base: ../acrobot_multi_step.yaml
overrides: ["simulation.steps=20", "controller=lmi_prism"]
seed: 2026
axes:
  - {path: plant.segments.stance_leg.mass, distribution: uniform, low: 4.5, high: 5.5, samples: 200}
metrics: [steps_walked, walked, peak_torque, rms_torque, rms_tracking_error, min_clearance, cost_of_transport]
