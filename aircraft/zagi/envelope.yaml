generated_by: cosim envelope zagi
note: measured in JSBSim under the autopilot; do not edit by hand
cruise_mps: 18.0
min_speed_mps: 13.5
max_speed_mps: 28.0
bank_limit_deg: 50.0
min_turn_radius_m: 27.705
climb_mps: 3.883
rate_hz: 100.0
turn_table:
- bank_deg: 20.0
  radius_m: 92.052
  formula_radius_m: 90.742
  altitude_dev_m: 0.098
  airspeed_dev_mps: 0.006
  mean_bank_deg: 20.01
  held: true
- bank_deg: 30.0
  radius_m: 57.728
  formula_radius_m: 57.205
  altitude_dev_m: 0.213
  airspeed_dev_mps: 0.015
  mean_bank_deg: 30.13
  held: true
- bank_deg: 40.0
  radius_m: 39.553
  formula_radius_m: 39.361
  altitude_dev_m: 0.321
  airspeed_dev_mps: 0.026
  mean_bank_deg: 40.27
  held: true
- bank_deg: 50.0
  radius_m: 27.705
  formula_radius_m: 27.713
  altitude_dev_m: 0.382
  airspeed_dev_mps: 0.048
  mean_bank_deg: 50.45
  held: true
level_flight:
- airspeed_mps: 13.0
  altitude_dev_m: 1.0919
  airspeed_err_mps: 0.0215
  alpha_max_rad: 0.1756
  throttle: 0.5006
  diverged: false
- airspeed_mps: 13.5
  altitude_dev_m: 0.7642
  airspeed_err_mps: 0.0095
  alpha_max_rad: 0.1594
  throttle: 0.5084
  diverged: false
- airspeed_mps: 14.0
  altitude_dev_m: 0.5223
  airspeed_err_mps: 0.0053
  alpha_max_rad: 0.1453
  throttle: 0.5185
  diverged: false
- airspeed_mps: 14.5
  altitude_dev_m: 0.3494
  airspeed_err_mps: 0.0028
  alpha_max_rad: 0.133
  throttle: 0.5302
  diverged: false
- airspeed_mps: 15.0
  altitude_dev_m: 0.2244
  airspeed_err_mps: 0.002
  alpha_max_rad: 0.1221
  throttle: 0.5429
  diverged: false
- airspeed_mps: 15.5
  altitude_dev_m: 0.1358
  airspeed_err_mps: 0.0015
  alpha_max_rad: 0.1125
  throttle: 0.5565
  diverged: false
- airspeed_mps: 16.0
  altitude_dev_m: 0.074
  airspeed_err_mps: 0.001
  alpha_max_rad: 0.1038
  throttle: 0.5705
  diverged: false
- airspeed_mps: 16.5
  altitude_dev_m: 0.0325
  airspeed_err_mps: 0.0008
  alpha_max_rad: 0.096
  throttle: 0.5851
  diverged: false
- airspeed_mps: 17.0
  altitude_dev_m: 0.0069
  airspeed_err_mps: 0.0006
  alpha_max_rad: 0.089
  throttle: 0.6003
  diverged: false
- airspeed_mps: 17.5
  altitude_dev_m: 0.006
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.0828
  throttle: 0.6156
  diverged: false
- airspeed_mps: 18.5
  altitude_dev_m: 0.0023
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.0715
  throttle: 0.647
  diverged: false
- airspeed_mps: 19.0
  altitude_dev_m: 0.0113
  airspeed_err_mps: 0.0006
  alpha_max_rad: 0.0667
  throttle: 0.6634
  diverged: false
- airspeed_mps: 19.5
  altitude_dev_m: 0.0315
  airspeed_err_mps: 0.0011
  alpha_max_rad: 0.0622
  throttle: 0.6798
  diverged: false
- airspeed_mps: 20.0
  altitude_dev_m: 0.0575
  airspeed_err_mps: 0.0016
  alpha_max_rad: 0.0581
  throttle: 0.6963
  diverged: false
- airspeed_mps: 20.5
  altitude_dev_m: 0.0887
  airspeed_err_mps: 0.0022
  alpha_max_rad: 0.0544
  throttle: 0.713
  diverged: false
- airspeed_mps: 21.0
  altitude_dev_m: 0.1245
  airspeed_err_mps: 0.0029
  alpha_max_rad: 0.051
  throttle: 0.7297
  diverged: false
- airspeed_mps: 21.5
  altitude_dev_m: 0.1645
  airspeed_err_mps: 0.0043
  alpha_max_rad: 0.0479
  throttle: 0.7469
  diverged: false
- airspeed_mps: 22.0
  altitude_dev_m: 0.2082
  airspeed_err_mps: 0.0057
  alpha_max_rad: 0.0451
  throttle: 0.7643
  diverged: false
- airspeed_mps: 22.5
  altitude_dev_m: 0.2554
  airspeed_err_mps: 0.0073
  alpha_max_rad: 0.0425
  throttle: 0.7818
  diverged: false
- airspeed_mps: 23.0
  altitude_dev_m: 0.3058
  airspeed_err_mps: 0.0089
  alpha_max_rad: 0.0401
  throttle: 0.7993
  diverged: false
- airspeed_mps: 23.5
  altitude_dev_m: 0.359
  airspeed_err_mps: 0.0106
  alpha_max_rad: 0.0379
  throttle: 0.8169
  diverged: false
- airspeed_mps: 24.0
  altitude_dev_m: 0.415
  airspeed_err_mps: 0.0124
  alpha_max_rad: 0.0359
  throttle: 0.8346
  diverged: false
- airspeed_mps: 24.5
  altitude_dev_m: 0.4733
  airspeed_err_mps: 0.0143
  alpha_max_rad: 0.0341
  throttle: 0.8523
  diverged: false
- airspeed_mps: 25.0
  altitude_dev_m: 0.5339
  airspeed_err_mps: 0.0162
  alpha_max_rad: 0.0325
  throttle: 0.8701
  diverged: false
- airspeed_mps: 25.5
  altitude_dev_m: 0.5965
  airspeed_err_mps: 0.0182
  alpha_max_rad: 0.031
  throttle: 0.888
  diverged: false
- airspeed_mps: 26.0
  altitude_dev_m: 0.6611
  airspeed_err_mps: 0.0206
  alpha_max_rad: 0.0296
  throttle: 0.906
  diverged: false
- airspeed_mps: 26.5
  altitude_dev_m: 0.7274
  airspeed_err_mps: 0.0233
  alpha_max_rad: 0.0284
  throttle: 0.9243
  diverged: false
- airspeed_mps: 27.0
  altitude_dev_m: 0.7952
  airspeed_err_mps: 0.0261
  alpha_max_rad: 0.0273
  throttle: 0.9428
  diverged: false
- airspeed_mps: 27.5
  altitude_dev_m: 0.8645
  airspeed_err_mps: 0.0289
  alpha_max_rad: 0.0263
  throttle: 0.9612
  diverged: false
- airspeed_mps: 28.0
  altitude_dev_m: 0.9352
  airspeed_err_mps: 0.0317
  alpha_max_rad: 0.0253
  throttle: 0.9798
  diverged: false
- airspeed_mps: 28.5
  altitude_dev_m: 1.0103
  airspeed_err_mps: 0.051
  alpha_max_rad: 0.0245
  throttle: 0.9979
  diverged: false
