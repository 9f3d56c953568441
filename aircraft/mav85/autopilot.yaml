generated_by: cosim design mav85
note: generated from the model; do not edit by hand
gains:
  roll_kp: 3.332890003
  roll_kd: 0.1194307539
  course_kp: 2.263204669
  course_ki: 0.603521245
  beta_kp: 0.7033235434
  beta_ki: 3.965028797
  yaw_kd: -0.1888496697
  pitch_kp: -2.307543314
  pitch_kd: -0.08381759924
  alt_kp: 0.1139059814
  alt_ki: 0.03417179442
  speed_kp: 0.07155343396
  speed_ki: 0.02146603019
  bank_limit_rad: 1.291543646
  pitch_limit_rad: 0.436332313
  alt_err_limit_m: 5.0
  aileron_max_rad: 0.4363
  elevator_max_rad: 0.4363
  rudder_max_rad: 0.4363
  elevator_trim_rad: 0.01014640539
  throttle_trim: 0.477096211
  theta_trim_rad: 0.02985930831
  alpha_trim_rad: 0.02985930831
  elevator_turn_rad: -0.09973791526
  throttle_turn: 0.02526464108
  theta_turn_rad: 0.006293735557
  bank_rate_rps: 3.490658504
  alpha_limit_rad: 0.178125
  alpha_kp: 1.999127682
  throttle_per_mps: 0.03553393655
  elevator_per_mps: 0.007098800089
  theta_per_mps: -0.007098913248
  alpha_zero_lift_rad: -0.01656032376
  trim_airspeed_mps: 13.41
  rate_hz: 120.0
design:
  trim:
    airspeed_mps: 13.41
    alpha_deg: 1.711
    elevator_deg: 0.581
    throttle: 0.4771
  loops:
    roll:
      gm_db: inf
      pm_deg: 71.458
      crossover_rps: 66.673
      bandwidth_rps: 25.388
      stable: true
      step_rise_s: 0.092
      step_overshoot_pct: 0.699
    yaw damper:
      gm_db: inf
      pm_deg: 96.556
      crossover_rps: 23.916
      bandwidth_rps: inf
      stable: true
      step_rise_s: inf
      step_overshoot_pct: inf
    sideslip:
      gm_db: 50.358
      pm_deg: 90.162
      crossover_rps: 3.017
      bandwidth_rps: 3.009
      stable: true
      step_rise_s: 0.758
      step_overshoot_pct: 0.0
    course:
      gm_db: 43.957
      pm_deg: 74.329
      crossover_rps: 1.601
      bandwidth_rps: 2.014
      stable: true
      step_rise_s: 0.942
      step_overshoot_pct: 10.98
    pitch:
      gm_db: inf
      pm_deg: 81.826
      crossover_rps: 47.596
      bandwidth_rps: 15.22
      stable: true
      step_rise_s: 0.158
      step_overshoot_pct: 1.314
    altitude:
      gm_db: 24.364
      pm_deg: 68.573
      crossover_rps: 1.501
      bandwidth_rps: 2.22
      stable: true
      step_rise_s: 0.85
      step_overshoot_pct: 12.031
    airspeed:
      gm_db: inf
      pm_deg: 109.071
      crossover_rps: 1.502
      bandwidth_rps: 0.843
      stable: true
      step_rise_s: 4.742
      step_overshoot_pct: 0.0
  trimmed_turns:
  - bank_deg: 10.0
    radius_m: 104.782
    alpha_deg: 1.76
    throttle: 0.477
  - bank_deg: 15.0
    radius_m: 68.814
    alpha_deg: 1.82
    throttle: 0.478
  - bank_deg: 20.0
    radius_m: 50.578
    alpha_deg: 1.9
    throttle: 0.478
  - bank_deg: 25.0
    radius_m: 39.419
    alpha_deg: 2.01
    throttle: 0.479
  - bank_deg: 30.0
    radius_m: 31.79
    alpha_deg: 2.15
    throttle: 0.479
  - bank_deg: 35.0
    radius_m: 26.171
    alpha_deg: 2.33
    throttle: 0.48
  - bank_deg: 40.0
    radius_m: 21.802
    alpha_deg: 2.56
    throttle: 0.482
  - bank_deg: 45.0
    radius_m: 18.259
    alpha_deg: 2.85
    throttle: 0.483
  - bank_deg: 50.0
    radius_m: 15.287
    alpha_deg: 3.24
    throttle: 0.486
  - bank_deg: 55.0
    radius_m: 12.723
    alpha_deg: 3.75
    throttle: 0.49
  - bank_deg: 60.0
    radius_m: 10.456
    alpha_deg: 4.45
    throttle: 0.496
  - bank_deg: 65.0
    radius_m: 8.408
    alpha_deg: 5.45
    throttle: 0.506
  - bank_deg: 66.0
    radius_m: 8.02
    alpha_deg: 5.71
    throttle: 0.509
  - bank_deg: 67.0
    radius_m: 7.637
    alpha_deg: 5.98
    throttle: 0.512
  - bank_deg: 68.0
    radius_m: 7.261
    alpha_deg: 6.28
    throttle: 0.516
  - bank_deg: 69.0
    radius_m: 6.889
    alpha_deg: 6.62
    throttle: 0.52
  - bank_deg: 70.0
    radius_m: 6.523
    alpha_deg: 6.98
    throttle: 0.525
  - bank_deg: 71.0
    radius_m: 6.162
    alpha_deg: 7.39
    throttle: 0.53
  - bank_deg: 72.0
    radius_m: 5.804
    alpha_deg: 7.84
    throttle: 0.537
  - bank_deg: 73.0
    radius_m: 5.451
    alpha_deg: 8.35
    throttle: 0.544
  - bank_deg: 74.0
    radius_m: 5.102
    alpha_deg: 8.92
    throttle: 0.553
