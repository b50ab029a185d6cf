# The high-gain observer's trade-off (section 6.1.2): a higher Theta converges faster but amplifies sensor
# noise. Theta against the noise of the q2 encoder (sampled at 1 kHz, held), 20 steps, 2 % initial estimate
# error, so that the RMS estimation error measures the noise response rather than the first transient.
name: observer_noise
description: High-gain observer Theta against hip-encoder noise, 5 x 5 grid, 20 steps.
base: ../acrobot_high_gain_observer.yaml
overrides:
  - "simulation.steps=20"
  - "observer={kind: high_gain, theta: 20, initial_error: 0.02, sensors: {q_hip: {kind: encoder, sample_rate: 1000, noise_std: 0.0, seed: 11}, qd_pivot: {kind: gyroscope, sample_rate: 1000, noise_std: 0.0, seed: 12}}}"
combine: product
axes:
  - {path: observer.theta, values: [10, 15, 20, 30, 40]}
  - {path: observer.sensors.q_hip.noise_std, values: [0.0, 0.0001, 0.0003, 0.001, 0.003]}
metrics: [steps_walked, walked, estimation_error, rms_tracking_error, peak_torque]
