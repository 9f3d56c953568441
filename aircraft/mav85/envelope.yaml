generated_by: cosim envelope mav85
note: measured in JSBSim under the autopilot; do not edit by hand
cruise_mps: 13.41
min_speed_mps: 6.91
max_speed_mps: 25.91
bank_limit_deg: 74.0
min_turn_radius_m: 5.047
climb_mps: 5.063
rate_hz: 120.0
turn_table:
- bank_deg: 20.0
  radius_m: 50.897
  formula_radius_m: 50.364
  altitude_dev_m: 0.026
  airspeed_dev_mps: 0.002
  mean_bank_deg: 19.89
  held: true
- bank_deg: 30.0
  radius_m: 31.895
  formula_radius_m: 31.75
  altitude_dev_m: 0.05
  airspeed_dev_mps: 0.004
  mean_bank_deg: 29.92
  held: true
- bank_deg: 40.0
  radius_m: 21.848
  formula_radius_m: 21.846
  altitude_dev_m: 0.078
  airspeed_dev_mps: 0.01
  mean_bank_deg: 39.96
  held: true
- bank_deg: 50.0
  radius_m: 15.305
  formula_radius_m: 15.382
  altitude_dev_m: 0.108
  airspeed_dev_mps: 0.016
  mean_bank_deg: 50.0
  held: true
- bank_deg: 60.0
  radius_m: 10.451
  formula_radius_m: 10.583
  altitude_dev_m: 0.141
  airspeed_dev_mps: 0.022
  mean_bank_deg: 60.05
  held: true
- bank_deg: 62.0
  radius_m: 9.603
  formula_radius_m: 9.747
  altitude_dev_m: 0.148
  airspeed_dev_mps: 0.022
  mean_bank_deg: 62.06
  held: true
- bank_deg: 64.0
  radius_m: 8.787
  formula_radius_m: 8.941
  altitude_dev_m: 0.156
  airspeed_dev_mps: 0.022
  mean_bank_deg: 64.07
  held: true
- bank_deg: 66.0
  radius_m: 8.0
  formula_radius_m: 8.162
  altitude_dev_m: 0.165
  airspeed_dev_mps: 0.022
  mean_bank_deg: 66.08
  held: true
- bank_deg: 68.0
  radius_m: 7.232
  formula_radius_m: 7.406
  altitude_dev_m: 0.175
  airspeed_dev_mps: 0.018
  mean_bank_deg: 68.1
  held: true
- bank_deg: 70.0
  radius_m: 6.488
  formula_radius_m: 6.672
  altitude_dev_m: 0.188
  airspeed_dev_mps: 0.014
  mean_bank_deg: 70.11
  held: true
- bank_deg: 72.0
  radius_m: 5.759
  formula_radius_m: 5.956
  altitude_dev_m: 0.215
  airspeed_dev_mps: 0.005
  mean_bank_deg: 72.13
  held: true
- bank_deg: 74.0
  radius_m: 5.047
  formula_radius_m: 5.256
  altitude_dev_m: 0.283
  airspeed_dev_mps: 0.01
  mean_bank_deg: 74.14
  held: true
level_flight:
- airspeed_mps: 6.41
  altitude_dev_m: 0.0557
  airspeed_err_mps: 0.291
  alpha_max_rad: 0.1878
  throttle: 0.2712
  diverged: false
- airspeed_mps: 6.91
  altitude_dev_m: 0.0374
  airspeed_err_mps: 0.0022
  alpha_max_rad: 0.1752
  throttle: 0.2752
  diverged: false
- airspeed_mps: 7.41
  altitude_dev_m: 0.016
  airspeed_err_mps: 0.0006
  alpha_max_rad: 0.1459
  throttle: 0.2865
  diverged: false
- airspeed_mps: 7.91
  altitude_dev_m: 0.0077
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.1233
  throttle: 0.2992
  diverged: false
- airspeed_mps: 8.41
  altitude_dev_m: 0.0038
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.1055
  throttle: 0.3127
  diverged: false
- airspeed_mps: 8.91
  altitude_dev_m: 0.0021
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0912
  throttle: 0.3274
  diverged: false
- airspeed_mps: 9.41
  altitude_dev_m: 0.001
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0795
  throttle: 0.3424
  diverged: false
- airspeed_mps: 9.91
  altitude_dev_m: 0.0005
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0697
  throttle: 0.3582
  diverged: false
- airspeed_mps: 10.41
  altitude_dev_m: 0.0002
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0614
  throttle: 0.3743
  diverged: false
- airspeed_mps: 10.91
  altitude_dev_m: 0.0001
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0542
  throttle: 0.3906
  diverged: false
- airspeed_mps: 11.41
  altitude_dev_m: 0.0
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0479
  throttle: 0.4073
  diverged: false
- airspeed_mps: 11.91
  altitude_dev_m: 0.0
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0425
  throttle: 0.4246
  diverged: false
- airspeed_mps: 12.41
  altitude_dev_m: 0.0
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0377
  throttle: 0.442
  diverged: false
- airspeed_mps: 12.91
  altitude_dev_m: 0.0
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0336
  throttle: 0.4595
  diverged: false
- airspeed_mps: 13.91
  altitude_dev_m: 0.0
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0266
  throttle: 0.4948
  diverged: false
- airspeed_mps: 14.41
  altitude_dev_m: 0.0001
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0237
  throttle: 0.5128
  diverged: false
- airspeed_mps: 14.91
  altitude_dev_m: 0.0001
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0212
  throttle: 0.5312
  diverged: false
- airspeed_mps: 15.41
  altitude_dev_m: 0.0002
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0189
  throttle: 0.5497
  diverged: false
- airspeed_mps: 15.91
  altitude_dev_m: 0.0002
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0169
  throttle: 0.5683
  diverged: false
- airspeed_mps: 16.41
  altitude_dev_m: 0.0003
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0151
  throttle: 0.587
  diverged: false
- airspeed_mps: 16.91
  altitude_dev_m: 0.0005
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.0134
  throttle: 0.6057
  diverged: false
- airspeed_mps: 17.41
  altitude_dev_m: 0.0006
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.012
  throttle: 0.6246
  diverged: false
- airspeed_mps: 17.91
  altitude_dev_m: 0.0008
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.0106
  throttle: 0.6436
  diverged: false
- airspeed_mps: 18.41
  altitude_dev_m: 0.001
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.0095
  throttle: 0.6626
  diverged: false
- airspeed_mps: 18.91
  altitude_dev_m: 0.0012
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.0084
  throttle: 0.6818
  diverged: false
- airspeed_mps: 19.41
  altitude_dev_m: 0.0014
  airspeed_err_mps: 0.0005
  alpha_max_rad: 0.0074
  throttle: 0.701
  diverged: false
- airspeed_mps: 19.91
  altitude_dev_m: 0.0016
  airspeed_err_mps: 0.0006
  alpha_max_rad: 0.0066
  throttle: 0.7204
  diverged: false
- airspeed_mps: 20.41
  altitude_dev_m: 0.0019
  airspeed_err_mps: 0.0007
  alpha_max_rad: 0.0058
  throttle: 0.7398
  diverged: false
- airspeed_mps: 20.91
  altitude_dev_m: 0.0021
  airspeed_err_mps: 0.0008
  alpha_max_rad: 0.0051
  throttle: 0.7594
  diverged: false
- airspeed_mps: 21.41
  altitude_dev_m: 0.0024
  airspeed_err_mps: 0.0009
  alpha_max_rad: 0.0045
  throttle: 0.779
  diverged: false
- airspeed_mps: 21.91
  altitude_dev_m: 0.0027
  airspeed_err_mps: 0.001
  alpha_max_rad: 0.0039
  throttle: 0.7987
  diverged: false
- airspeed_mps: 22.41
  altitude_dev_m: 0.003
  airspeed_err_mps: 0.0012
  alpha_max_rad: 0.0034
  throttle: 0.8185
  diverged: false
- airspeed_mps: 22.91
  altitude_dev_m: 0.0032
  airspeed_err_mps: 0.0014
  alpha_max_rad: 0.003
  throttle: 0.8388
  diverged: false
- airspeed_mps: 23.41
  altitude_dev_m: 0.0035
  airspeed_err_mps: 0.0015
  alpha_max_rad: 0.0026
  throttle: 0.8591
  diverged: false
- airspeed_mps: 23.91
  altitude_dev_m: 0.0039
  airspeed_err_mps: 0.0017
  alpha_max_rad: 0.0022
  throttle: 0.8796
  diverged: false
- airspeed_mps: 24.41
  altitude_dev_m: 0.0042
  airspeed_err_mps: 0.0019
  alpha_max_rad: 0.0019
  throttle: 0.9001
  diverged: false
- airspeed_mps: 24.91
  altitude_dev_m: 0.0045
  airspeed_err_mps: 0.0021
  alpha_max_rad: 0.0016
  throttle: 0.9208
  diverged: false
- airspeed_mps: 25.41
  altitude_dev_m: 0.0049
  airspeed_err_mps: 0.0023
  alpha_max_rad: 0.0014
  throttle: 0.9415
  diverged: false
- airspeed_mps: 25.91
  altitude_dev_m: 0.0052
  airspeed_err_mps: 0.0025
  alpha_max_rad: 0.0012
  throttle: 0.9623
  diverged: false
- airspeed_mps: 26.41
  altitude_dev_m: 0.0055
  airspeed_err_mps: 0.0028
  alpha_max_rad: 0.001
  throttle: 0.9832
  diverged: false
