generated_by: cosim design zagi
note: generated from the model; do not edit by hand
gains:
  roll_kp: 1.095514635
  roll_kd: 0.151505946
  course_kp: 0.7278659675
  course_ki: 0.04852439783
  beta_kp: 0.0
  beta_ki: 0.0
  yaw_kd: 0.0
  pitch_kp: -1.809124278
  pitch_kd: -0.1279246092
  alt_kp: 0.03198641589
  alt_ki: 0.003198641589
  speed_kp: 0.1028178424
  speed_ki: 0.01028178424
  bank_limit_rad: 0.872664626
  pitch_limit_rad: 0.3490658504
  alt_err_limit_m: 10.0
  aileron_max_rad: 0.4362999991
  elevator_max_rad: 0.4362999991
  rudder_max_rad: 0.4363
  elevator_trim_rad: -0.2067260806
  throttle_trim: 0.6310778744
  theta_trim_rad: 0.0773372543
  alpha_trim_rad: 0.0773372543
  elevator_turn_rad: -0.205038176
  throttle_turn: 0.05695371293
  theta_turn_rad: 0.02051957099
  bank_rate_rps: 1.570796327
  alpha_limit_rad: 0.21204
  alpha_kp: 3.47760723
  throttle_per_mps: 0.03153120637
  elevator_per_mps: 0.01976596381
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
      gm_db: 22.35
      pm_deg: 59.34
      crossover_rps: 13.517
      phase_crossover_rps: 68.768
      delay_margin_ms: 76.62
      delay_margin_frames: 7.662
      stable: true
      step_rise_s: 0.34
      step_overshoot_pct: 2.78
      step_settle_5pct_s: 0.6
      step_settle_2pct_s: 1.71
    course:
      gm_db: 20.563
      pm_deg: 74.099
      crossover_rps: 0.4
      phase_crossover_rps: 3.193
      delay_margin_ms: 3233.625
      delay_margin_frames: 323.362
      stable: true
      step_rise_s: 3.56
      step_overshoot_pct: 11.001
      step_settle_5pct_s: 23.14
      step_settle_2pct_s: 34.12
    pitch:
      gm_db: 19.969
      pm_deg: 45.277
      crossover_rps: 17.854
      phase_crossover_rps: 53.496
      delay_margin_ms: 44.261
      delay_margin_frames: 4.426
      stable: true
      step_rise_s: 0.42
      step_overshoot_pct: 1.963
      step_settle_5pct_s: 0.69
      step_settle_2pct_s: 0.78
    altitude:
      gm_db: 27.024
      pm_deg: 70.568
      crossover_rps: 0.488
      phase_crossover_rps: 5.83
      delay_margin_ms: 2521.561
      delay_margin_frames: 252.156
      stable: true
      step_rise_s: 2.59
      step_overshoot_pct: 14.438
      step_settle_5pct_s: 17.82
      step_settle_2pct_s: 22.75
    airspeed:
      gm_db: 33.535
      pm_deg: 102.235
      crossover_rps: 0.5
      phase_crossover_rps: 24.592
      delay_margin_ms: 3568.675
      delay_margin_frames: 356.868
      stable: true
      step_rise_s: 6.01
      step_overshoot_pct: 0.0
      step_settle_5pct_s: 9.18
      step_settle_2pct_s: 25.21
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
