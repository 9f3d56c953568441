generated_by: python -m cosim.flight.design zagi
note: generated from the model; do not edit by hand
gains:
  roll_kp: 2.684516356
  roll_kd: 0.2530287415
  course_kp: 1.087177021
  course_ki: 0.1087177021
  beta_kp: 0.0
  beta_ki: 0.0
  yaw_kd: 0.0
  pitch_kp: -2.280193891
  pitch_kd: -0.1562973187
  alt_kp: 0.04141345299
  alt_ki: 0.005797883418
  speed_kp: 0.1422306206
  speed_ki: 0.0227568993
  bank_limit_rad: 0.872664626
  pitch_limit_rad: 0.3490658504
  alt_err_limit_m: 10.0
  aileron_max_rad: 0.4363
  elevator_max_rad: 0.4363
  rudder_max_rad: 0.4363
  elevator_trim_rad: -0.2067265133
  throttle_trim: 0.6310778928
  theta_trim_rad: 0.07733728746
  alpha_trim_rad: 0.07733728746
  elevator_turn_rad: -0.2074367112
  throttle_turn: 0.05779493756
  bank_rate_rps: 1.570796327
  alpha_limit_rad: 0.21204
  alpha_kp: 3.477607106
  throttle_per_mps: 0.03153120569
  elevator_per_mps: 0.01976598066
  theta_per_mps: -0.01133366362
  alpha_zero_lift_rad: -0.02326995581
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
      pm_deg: 76.97
      crossover_rps: 27.088
      bandwidth_rps: 34.019
      stable: true
    course:
      gm_db: 21.537
      pm_deg: 80.054
      crossover_rps: 0.6
      bandwidth_rps: 0.697
      stable: true
    pitch:
      gm_db: inf
      pm_deg: 71.061
      crossover_rps: 22.489
      bandwidth_rps: 34.17
      stable: true
    altitude:
      gm_db: 26.562
      pm_deg: 76.335
      crossover_rps: 0.7
      bandwidth_rps: 1.0
      stable: true
    airspeed:
      gm_db: inf
      pm_deg: 98.798
      crossover_rps: 0.8
      bandwidth_rps: 0.691
      stable: true
  trimmed_turns:
  - bank_deg: 10.0
    radius_m: 188.67
    alpha_deg: 4.52
    throttle: 0.632
  - bank_deg: 15.0
    radius_m: 124.118
    alpha_deg: 4.63
    throttle: 0.633
  - bank_deg: 20.0
    radius_m: 91.363
    alpha_deg: 4.78
    throttle: 0.635
  - bank_deg: 25.0
    radius_m: 71.313
    alpha_deg: 5.0
    throttle: 0.637
  - bank_deg: 30.0
    radius_m: 57.604
    alpha_deg: 5.28
    throttle: 0.639
  - bank_deg: 35.0
    radius_m: 47.508
    alpha_deg: 5.64
    throttle: 0.643
  - bank_deg: 40.0
    radius_m: 39.66
    alpha_deg: 6.1
    throttle: 0.648
  - bank_deg: 45.0
    radius_m: 33.298
    alpha_deg: 6.69
    throttle: 0.655
  - bank_deg: 50.0
    radius_m: 27.965
    alpha_deg: 7.46
    throttle: 0.664
  - bank_deg: 55.0
    radius_m: 23.367
    alpha_deg: 8.48
    throttle: 0.678
  - bank_deg: 60.0
    radius_m: 19.303
    alpha_deg: 9.86
    throttle: 0.7
