generated_by: cosim envelope mav85
note: measured in JSBSim under the autopilot; do not edit by hand
cruise_mps: 13.41
min_speed_mps: 7.41
max_speed_mps: 25.91
bank_limit_deg: 74.0
min_turn_radius_m: 5.074
climb_mps: 5.063
rate_hz: 120.0
turn_table:
- bank_deg: 20.0
  radius_m: 51.559
  formula_radius_m: 50.364
  altitude_dev_m: 0.082
  airspeed_dev_mps: 0.001
  mean_bank_deg: 19.66
  held: true
- bank_deg: 30.0
  radius_m: 32.138
  formula_radius_m: 31.75
  altitude_dev_m: 0.127
  airspeed_dev_mps: 0.003
  mean_bank_deg: 29.74
  held: true
- bank_deg: 40.0
  radius_m: 21.957
  formula_radius_m: 21.846
  altitude_dev_m: 0.167
  airspeed_dev_mps: 0.008
  mean_bank_deg: 39.82
  held: true
- bank_deg: 50.0
  radius_m: 15.359
  formula_radius_m: 15.382
  altitude_dev_m: 0.197
  airspeed_dev_mps: 0.014
  mean_bank_deg: 49.91
  held: true
- bank_deg: 60.0
  radius_m: 10.477
  formula_radius_m: 10.583
  altitude_dev_m: 0.222
  airspeed_dev_mps: 0.023
  mean_bank_deg: 59.99
  held: true
- bank_deg: 62.0
  radius_m: 9.625
  formula_radius_m: 9.747
  altitude_dev_m: 0.23
  airspeed_dev_mps: 0.024
  mean_bank_deg: 62.0
  held: true
- bank_deg: 64.0
  radius_m: 8.802
  formula_radius_m: 8.941
  altitude_dev_m: 0.24
  airspeed_dev_mps: 0.026
  mean_bank_deg: 64.02
  held: true
- bank_deg: 66.0
  radius_m: 8.009
  formula_radius_m: 8.162
  altitude_dev_m: 0.255
  airspeed_dev_mps: 0.032
  mean_bank_deg: 66.04
  held: true
- bank_deg: 68.0
  radius_m: 7.238
  formula_radius_m: 7.406
  altitude_dev_m: 0.278
  airspeed_dev_mps: 0.034
  mean_bank_deg: 68.05
  held: true
- bank_deg: 70.0
  radius_m: 6.492
  formula_radius_m: 6.672
  altitude_dev_m: 0.313
  airspeed_dev_mps: 0.043
  mean_bank_deg: 70.06
  held: true
- bank_deg: 72.0
  radius_m: 5.769
  formula_radius_m: 5.956
  altitude_dev_m: 0.374
  airspeed_dev_mps: 0.053
  mean_bank_deg: 72.05
  held: true
- bank_deg: 74.0
  radius_m: 5.074
  formula_radius_m: 5.256
  altitude_dev_m: 0.493
  airspeed_dev_mps: 0.079
  mean_bank_deg: 74.04
  held: true
level_flight:
- airspeed_mps: 6.91
  altitude_dev_m: 0.0946
  airspeed_err_mps: 0.0057
  alpha_max_rad: 0.1819
  throttle: 0.2761
  diverged: false
- airspeed_mps: 7.41
  altitude_dev_m: 0.0335
  airspeed_err_mps: 0.0007
  alpha_max_rad: 0.1511
  throttle: 0.2866
  diverged: false
- airspeed_mps: 7.91
  altitude_dev_m: 0.0113
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.1267
  throttle: 0.2992
  diverged: false
- airspeed_mps: 8.41
  altitude_dev_m: 0.0037
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.1077
  throttle: 0.3127
  diverged: false
- airspeed_mps: 8.91
  altitude_dev_m: 0.0009
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0926
  throttle: 0.3274
  diverged: false
- airspeed_mps: 9.41
  altitude_dev_m: 0.0003
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0805
  throttle: 0.3424
  diverged: false
- airspeed_mps: 9.91
  altitude_dev_m: 0.0001
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0704
  throttle: 0.3582
  diverged: false
- airspeed_mps: 10.41
  altitude_dev_m: 0.0001
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0618
  throttle: 0.3743
  diverged: false
- airspeed_mps: 10.91
  altitude_dev_m: 0.0002
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0544
  throttle: 0.3906
  diverged: false
- airspeed_mps: 11.41
  altitude_dev_m: 0.0002
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0481
  throttle: 0.4073
  diverged: false
- airspeed_mps: 11.91
  altitude_dev_m: 0.0001
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0426
  throttle: 0.4246
  diverged: false
- airspeed_mps: 12.41
  altitude_dev_m: 0.0
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0378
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
  alpha_max_rad: 0.0238
  throttle: 0.5128
  diverged: false
- airspeed_mps: 14.91
  altitude_dev_m: 0.0002
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.0213
  throttle: 0.5312
  diverged: false
- airspeed_mps: 15.41
  altitude_dev_m: 0.0003
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.019
  throttle: 0.5497
  diverged: false
- airspeed_mps: 15.91
  altitude_dev_m: 0.0005
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0171
  throttle: 0.5683
  diverged: false
- airspeed_mps: 16.41
  altitude_dev_m: 0.0007
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0153
  throttle: 0.587
  diverged: false
- airspeed_mps: 16.91
  altitude_dev_m: 0.001
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0138
  throttle: 0.6057
  diverged: false
- airspeed_mps: 17.41
  altitude_dev_m: 0.0013
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.0124
  throttle: 0.6246
  diverged: false
- airspeed_mps: 17.91
  altitude_dev_m: 0.0016
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.0112
  throttle: 0.6436
  diverged: false
- airspeed_mps: 18.41
  altitude_dev_m: 0.002
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.0101
  throttle: 0.6626
  diverged: false
- airspeed_mps: 18.91
  altitude_dev_m: 0.0024
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.0092
  throttle: 0.6818
  diverged: false
- airspeed_mps: 19.41
  altitude_dev_m: 0.0028
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.0083
  throttle: 0.7011
  diverged: false
- airspeed_mps: 19.91
  altitude_dev_m: 0.0032
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.0075
  throttle: 0.7204
  diverged: false
- airspeed_mps: 20.41
  altitude_dev_m: 0.0037
  airspeed_err_mps: 0.0005
  alpha_max_rad: 0.0069
  throttle: 0.7398
  diverged: false
- airspeed_mps: 20.91
  altitude_dev_m: 0.0042
  airspeed_err_mps: 0.0006
  alpha_max_rad: 0.0063
  throttle: 0.7594
  diverged: false
- airspeed_mps: 21.41
  altitude_dev_m: 0.0047
  airspeed_err_mps: 0.0007
  alpha_max_rad: 0.0058
  throttle: 0.779
  diverged: false
- airspeed_mps: 21.91
  altitude_dev_m: 0.0052
  airspeed_err_mps: 0.0008
  alpha_max_rad: 0.0053
  throttle: 0.7987
  diverged: false
- airspeed_mps: 22.41
  altitude_dev_m: 0.0058
  airspeed_err_mps: 0.0009
  alpha_max_rad: 0.0049
  throttle: 0.8185
  diverged: false
- airspeed_mps: 22.91
  altitude_dev_m: 0.0064
  airspeed_err_mps: 0.001
  alpha_max_rad: 0.0045
  throttle: 0.8388
  diverged: false
- airspeed_mps: 23.41
  altitude_dev_m: 0.0069
  airspeed_err_mps: 0.0012
  alpha_max_rad: 0.0043
  throttle: 0.8591
  diverged: false
- airspeed_mps: 23.91
  altitude_dev_m: 0.0075
  airspeed_err_mps: 0.0013
  alpha_max_rad: 0.004
  throttle: 0.8796
  diverged: false
- airspeed_mps: 24.41
  altitude_dev_m: 0.0081
  airspeed_err_mps: 0.0015
  alpha_max_rad: 0.0038
  throttle: 0.9001
  diverged: false
- airspeed_mps: 24.91
  altitude_dev_m: 0.0087
  airspeed_err_mps: 0.0016
  alpha_max_rad: 0.0036
  throttle: 0.9208
  diverged: false
- airspeed_mps: 25.41
  altitude_dev_m: 0.0094
  airspeed_err_mps: 0.0018
  alpha_max_rad: 0.0034
  throttle: 0.9415
  diverged: false
- airspeed_mps: 25.91
  altitude_dev_m: 0.01
  airspeed_err_mps: 0.002
  alpha_max_rad: 0.0033
  throttle: 0.9623
  diverged: false
- airspeed_mps: 26.41
  altitude_dev_m: 0.0107
  airspeed_err_mps: 0.0022
  alpha_max_rad: 0.0032
  throttle: 0.9832
  diverged: false
