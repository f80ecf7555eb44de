analysis: VLS-1 pitch plane, first-stage flight 10-55 s (paper Section 4)
description: Rigid-body pitch loop (Eqs. 14-15) with PI + rate feedback (Fig. 2),
  ideal actuator (the paper's preliminary analysis), saturation ±3°, synthetic Alcantara-like
  wind.
vehicle:
  source: ../shared/reference/domain-notes.md §3 (estimated)
  table:
  - t: 10 s
    u: 135 m/s
    Z_alpha: 1.7 m/s^2/rad
    Z_beta: 21.8 m/s^2/rad
    mu_alpha: 0.51 1/s^2
    mu_beta: 7.1 1/s^2
    mu_q: 0.01 1/s
    g: 9.807 m/s^2
  - t: 25 s
    u: 334 m/s
    Z_alpha: 11 m/s^2/rad
    Z_beta: 27 m/s^2/rad
    mu_alpha: 3.0 1/s^2
    mu_beta: 8.2 1/s^2
    mu_q: 0.02 1/s
    g: 9.798 m/s^2
  - t: 40 s
    u: 588 m/s
    Z_alpha: 20 m/s^2/rad
    Z_beta: 34 m/s^2/rad
    mu_alpha: 4.5 1/s^2
    mu_beta: 9.9 1/s^2
    mu_q: 0.03 1/s
    g: 9.777 m/s^2
  - t: 55 s
    u: 930 m/s
    Z_alpha: 16 m/s^2/rad
    Z_beta: 44.6 m/s^2/rad
    mu_alpha: 3.2 1/s^2
    mu_beta: 11.3 1/s^2
    mu_q: 0.03 1/s
    g: 9.751 m/s^2
trajectory:
  pitch_program:
  - t: 10 s
    theta: 3.0000 deg
  - t: 12.5 s
    theta: 3.6098 deg
  - t: 15 s
    theta: 4.2006 deg
  - t: 17.5 s
    theta: 4.7760 deg
  - t: 20 s
    theta: 5.3385 deg
  - t: 22.5 s
    theta: 5.8899 deg
  - t: 25 s
    theta: 6.4315 deg
  - t: 27.5 s
    theta: 6.9575 deg
  - t: 30 s
    theta: 7.4635 deg
  - t: 32.5 s
    theta: 8.0819 deg
  - t: 35 s
    theta: 8.6903 deg
  - t: 37.5 s
    theta: 9.2895 deg
  - t: 40 s
    theta: 9.8802 deg
  - t: 42.5 s
    theta: 10.4563 deg
  - t: 45 s
    theta: 11.0126 deg
  - t: 47.5 s
    theta: 11.5513 deg
  - t: 50 s
    theta: 12.0742 deg
  - t: 52.5 s
    theta: 12.5827 deg
  - t: 55 s
    theta: 13.0781 deg
  altitude:
  - t: 0 s
    h: 0 m
  - t: 5 s
    h: 0.15 km
  - t: 10 s
    h: 0.7 km
  - t: 15 s
    h: 1.6 km
  - t: 20 s
    h: 2.7 km
  - t: 25 s
    h: 4.0 km
  - t: 30 s
    h: 5.8 km
  - t: 35 s
    h: 8.0 km
  - t: 40 s
    h: 10.7 km
  - t: 45 s
    h: 13.3 km
  - t: 50 s
    h: 16.1 km
  - t: 55 s
    h: 19.0 km
controller:
  gains:
  - t: 10 s
    K_p: 1.4307 deg/deg
    K_i: 0.2609 1/s
    K_d: 0.2687 s
actuator:
  model: first_order
  beta_max: 3 deg
  bandwidth: 5 Hz
  delay: 0.03 s
wind:
  profile:
    synthetic:
      peak: -9.2636 m/s
      build_up_altitude: 2 km
      decay_start: 17.5 km
      decay_end: 20 km
  gust:
    amplitude: -5.7946 m/s
    altitude: 2907.6 m
    ramp: 421.7 m
    plateau: 356.5 m
  factor: 1
simulation:
  start: 10 s
  end: 55 s
  step: 10 ms
criteria:
  attitude_error_limit: 5 deg
  wind_factor_search:
    min: 1
    max: 10
    resolution: 0.01
    scan_step: 0.25
  margins:
    slew_rate_factor: 1.5
    uncertainty_factor: 1.0
dispersions:
  runs: 60
  seed: 7
  vehicle:
    mu_alpha:
      std: 10 %
    Z_alpha:
      distribution: uniform
      half_width: 20 %
    mu_beta:
      std: 0.3 1/s^2
  controller:
    K_p:
      std: 3 %
  wind:
    factor:
      std: 2.0
  correlation:
    names:
    - vehicle.mu_alpha
    - vehicle.Z_alpha
    matrix:
    - - 1
      - 0.6
    - - 0.6
      - 1
  actuator:
    bandwidth:
      std: 20 %
    delay:
      std: 0.01 s
