generated_by: cosim design zagi
note: generated from the model; do not edit by hand
gains:
  roll_kp: 2.686175258
  roll_kd: 0.2530302928
  course_kp: 1.098496103
  course_ki: 0.1098496103
  beta_kp: 0.0
  beta_ki: 0.0
  yaw_kd: 0.0
  pitch_kp: -2.280193937
  pitch_kd: -0.1562973184
  alt_kp: 0.04141344899
  alt_ki: 0.005797882858
  speed_kp: 0.1422306387
  speed_ki: 0.02275690219
  bank_limit_rad: 0.872664626
  pitch_limit_rad: 0.3490658504
  alt_err_limit_m: 10.0
  aileron_max_rad: 0.4363
  elevator_max_rad: 0.4363
  rudder_max_rad: 0.4363
  elevator_trim_rad: -0.206726081
  throttle_trim: 0.6310778744
  theta_trim_rad: 0.0773372543
  alpha_trim_rad: 0.0773372543
  elevator_turn_rad: -0.2050381765
  throttle_turn: 0.05695371293
  theta_turn_rad: 0.02051957099
  bank_rate_rps: 1.570796327
  alpha_limit_rad: 0.21204
  alpha_kp: 3.477607226
  throttle_per_mps: 0.03153120637
  elevator_per_mps: 0.01976596386
  theta_per_mps: -0.01133366237
  alpha_zero_lift_rad: -0.02326997807
  trim_airspeed_mps: 18.0
  rate_hz: 100.0
design:
  trim:
    airspeed_mps: 18.0
    alpha_deg: 4.431
    elevator_deg: -11.845
    throttle: 0.6311
  loops:
    roll:
      gm_db: inf
      pm_deg: 76.96
      crossover_rps: 27.088
      bandwidth_rps: 10.28
      stable: true
      step_rise_s: 0.22
      step_overshoot_pct: 0.712
    course:
      gm_db: 47.766
      pm_deg: 79.127
      crossover_rps: 0.6
      bandwidth_rps: 0.708
      stable: true
      step_rise_s: 2.75
      step_overshoot_pct: 10.488
    pitch:
      gm_db: inf
      pm_deg: 71.061
      crossover_rps: 22.489
      bandwidth_rps: 17.515
      stable: true
      step_rise_s: 0.41
      step_overshoot_pct: 1.532
    altitude:
      gm_db: 26.562
      pm_deg: 76.336
      crossover_rps: 0.7
      bandwidth_rps: 1.0
      stable: true
      step_rise_s: 2.14
      step_overshoot_pct: 7.533
    airspeed:
      gm_db: inf
      pm_deg: 98.785
      crossover_rps: 0.8
      bandwidth_rps: 0.719
      stable: true
      step_rise_s: 3.15
      step_overshoot_pct: 0.539
  trimmed_turns:
  - bank_deg: 10.0
    radius_m: 190.37
    alpha_deg: 4.52
    throttle: 0.632
  - bank_deg: 15.0
    radius_m: 125.177
    alpha_deg: 4.62
    throttle: 0.633
  - bank_deg: 20.0
    radius_m: 92.113
    alpha_deg: 4.78
    throttle: 0.634
  - bank_deg: 25.0
    radius_m: 71.88
    alpha_deg: 4.99
    throttle: 0.637
  - bank_deg: 30.0
    radius_m: 58.05
    alpha_deg: 5.26
    throttle: 0.639
  - bank_deg: 35.0
    radius_m: 47.867
    alpha_deg: 5.62
    throttle: 0.643
  - bank_deg: 40.0
    radius_m: 39.954
    alpha_deg: 6.08
    throttle: 0.648
  - bank_deg: 45.0
    radius_m: 33.542
    alpha_deg: 6.66
    throttle: 0.655
  - bank_deg: 50.0
    radius_m: 28.169
    alpha_deg: 7.42
    throttle: 0.664
  - bank_deg: 55.0
    radius_m: 23.539
    alpha_deg: 8.43
    throttle: 0.677
  - bank_deg: 60.0
    radius_m: 19.452
    alpha_deg: 9.79
    throttle: 0.699
