generated_by: python -m cosim.flight.design zagi
note: generated from the model; do not edit by hand
gains:
  roll_kp: 2.684516356035215
  roll_kd: 0.2530287414602584
  course_kp: 1.0871770208390992
  course_ki: 0.1087177020839099
  beta_kp: 0.0
  beta_ki: 0.0
  yaw_kd: 0.0
  pitch_kp: -2.2801938909666077
  pitch_kd: -0.1562973186711852
  alt_kp: 0.041413452985883295
  alt_ki: 0.005797883418023661
  speed_kp: 0.14223062061510114
  speed_ki: 0.02275689929841618
  bank_limit_rad: 0.8726646259971648
  pitch_limit_rad: 0.3490658503988659
  alt_err_limit_m: 10.0
  aileron_max_rad: 0.4363
  elevator_max_rad: 0.4363
  rudder_max_rad: 0.4363
  elevator_trim_rad: -0.2067265132984875
  throttle_trim: 0.6310778928321507
  theta_trim_rad: 0.07733728746057585
  alpha_trim_rad: 0.07733728746057585
  elevator_turn_rad: -0.2074367111745307
  throttle_turn: 0.0577949375556167
  bank_rate_rps: 1.5707963267948966
  alpha_limit_rad: 0.21204
  alpha_kp: 3.477607106146176
  throttle_per_mps: 0.031531205687889474
  elevator_per_mps: 0.01976598065830512
  theta_per_mps: -0.011333663619923641
  alpha_zero_lift_rad: -0.023269955813979552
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
      pm_deg: 76.336
      crossover_rps: 0.7
      bandwidth_rps: 1.0
      stable: true
    airspeed:
      gm_db: inf
      pm_deg: 98.85
      crossover_rps: 0.801
      bandwidth_rps: 0.649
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
