generated_by: python -m cosim.flight.envelope mav85
note: measured in JSBSim under the autopilot; do not edit by hand
cruise_mps: 13.41
min_speed_mps: 7.41
max_speed_mps: 25.91
bank_limit_deg: 74.0
min_turn_radius_m: 5.048
climb_mps: 5.063
rate_hz: 120.0
turn_table:
- bank_deg: 20.0
  radius_m: 50.898
  formula_radius_m: 50.364
  altitude_dev_m: 0.029
  airspeed_dev_mps: 0.002
  mean_bank_deg: 19.89
  held: true
- bank_deg: 30.0
  radius_m: 31.896
  formula_radius_m: 31.75
  altitude_dev_m: 0.055
  airspeed_dev_mps: 0.004
  mean_bank_deg: 29.92
  held: true
- bank_deg: 40.0
  radius_m: 21.848
  formula_radius_m: 21.846
  altitude_dev_m: 0.086
  airspeed_dev_mps: 0.009
  mean_bank_deg: 39.96
  held: true
- bank_deg: 50.0
  radius_m: 15.306
  formula_radius_m: 15.382
  altitude_dev_m: 0.12
  airspeed_dev_mps: 0.015
  mean_bank_deg: 50.0
  held: true
- bank_deg: 60.0
  radius_m: 10.452
  formula_radius_m: 10.583
  altitude_dev_m: 0.159
  airspeed_dev_mps: 0.021
  mean_bank_deg: 60.05
  held: true
- bank_deg: 62.0
  radius_m: 9.604
  formula_radius_m: 9.747
  altitude_dev_m: 0.169
  airspeed_dev_mps: 0.021
  mean_bank_deg: 62.06
  held: true
- bank_deg: 64.0
  radius_m: 8.788
  formula_radius_m: 8.941
  altitude_dev_m: 0.179
  airspeed_dev_mps: 0.021
  mean_bank_deg: 64.07
  held: true
- bank_deg: 66.0
  radius_m: 8.0
  formula_radius_m: 8.162
  altitude_dev_m: 0.191
  airspeed_dev_mps: 0.022
  mean_bank_deg: 66.08
  held: true
- bank_deg: 68.0
  radius_m: 7.233
  formula_radius_m: 7.406
  altitude_dev_m: 0.205
  airspeed_dev_mps: 0.017
  mean_bank_deg: 68.1
  held: true
- bank_deg: 70.0
  radius_m: 6.489
  formula_radius_m: 6.672
  altitude_dev_m: 0.223
  airspeed_dev_mps: 0.013
  mean_bank_deg: 70.11
  held: true
- bank_deg: 72.0
  radius_m: 5.76
  formula_radius_m: 5.956
  altitude_dev_m: 0.259
  airspeed_dev_mps: 0.004
  mean_bank_deg: 72.13
  held: true
- bank_deg: 74.0
  radius_m: 5.048
  formula_radius_m: 5.256
  altitude_dev_m: 0.353
  airspeed_dev_mps: 0.01
  mean_bank_deg: 74.14
  held: true
level_flight:
- airspeed_mps: 6.91
  altitude_dev_m: 0.8506
  airspeed_err_mps: 0.0507
  alpha_max_rad: 0.1804
  throttle: 0.2725
  diverged: false
- airspeed_mps: 7.41
  altitude_dev_m: 0.6201
  airspeed_err_mps: 0.0245
  alpha_max_rad: 0.1495
  throttle: 0.2854
  diverged: false
- airspeed_mps: 7.91
  altitude_dev_m: 0.4613
  airspeed_err_mps: 0.0123
  alpha_max_rad: 0.1259
  throttle: 0.2988
  diverged: false
- airspeed_mps: 8.41
  altitude_dev_m: 0.3473
  airspeed_err_mps: 0.0071
  alpha_max_rad: 0.1074
  throttle: 0.3126
  diverged: false
- airspeed_mps: 8.91
  altitude_dev_m: 0.2638
  airspeed_err_mps: 0.004
  alpha_max_rad: 0.0925
  throttle: 0.3274
  diverged: false
- airspeed_mps: 9.41
  altitude_dev_m: 0.2015
  airspeed_err_mps: 0.0026
  alpha_max_rad: 0.0805
  throttle: 0.3424
  diverged: false
- airspeed_mps: 9.91
  altitude_dev_m: 0.1541
  airspeed_err_mps: 0.0016
  alpha_max_rad: 0.0709
  throttle: 0.3582
  diverged: false
- airspeed_mps: 10.41
  altitude_dev_m: 0.117
  airspeed_err_mps: 0.0011
  alpha_max_rad: 0.0626
  throttle: 0.3743
  diverged: false
- airspeed_mps: 10.91
  altitude_dev_m: 0.0874
  airspeed_err_mps: 0.0009
  alpha_max_rad: 0.0553
  throttle: 0.3906
  diverged: false
- airspeed_mps: 11.41
  altitude_dev_m: 0.0634
  airspeed_err_mps: 0.0007
  alpha_max_rad: 0.0489
  throttle: 0.4073
  diverged: false
- airspeed_mps: 11.91
  altitude_dev_m: 0.0434
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.0433
  throttle: 0.4246
  diverged: false
- airspeed_mps: 12.41
  altitude_dev_m: 0.0267
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.0383
  throttle: 0.442
  diverged: false
- airspeed_mps: 12.91
  altitude_dev_m: 0.0124
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0338
  throttle: 0.4595
  diverged: false
- airspeed_mps: 13.91
  altitude_dev_m: 0.0107
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0283
  throttle: 0.4948
  diverged: false
- airspeed_mps: 14.41
  altitude_dev_m: 0.0202
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.0269
  throttle: 0.5128
  diverged: false
- airspeed_mps: 14.91
  altitude_dev_m: 0.0285
  airspeed_err_mps: 0.0007
  alpha_max_rad: 0.0257
  throttle: 0.5312
  diverged: false
- airspeed_mps: 15.41
  altitude_dev_m: 0.036
  airspeed_err_mps: 0.0011
  alpha_max_rad: 0.0246
  throttle: 0.5497
  diverged: false
- airspeed_mps: 15.91
  altitude_dev_m: 0.0427
  airspeed_err_mps: 0.0015
  alpha_max_rad: 0.0236
  throttle: 0.5682
  diverged: false
- airspeed_mps: 16.41
  altitude_dev_m: 0.0486
  airspeed_err_mps: 0.0019
  alpha_max_rad: 0.0227
  throttle: 0.5869
  diverged: false
- airspeed_mps: 16.91
  altitude_dev_m: 0.0541
  airspeed_err_mps: 0.0024
  alpha_max_rad: 0.0218
  throttle: 0.6057
  diverged: false
- airspeed_mps: 17.41
  altitude_dev_m: 0.059
  airspeed_err_mps: 0.0029
  alpha_max_rad: 0.021
  throttle: 0.6245
  diverged: false
- airspeed_mps: 17.91
  altitude_dev_m: 0.0634
  airspeed_err_mps: 0.0035
  alpha_max_rad: 0.0202
  throttle: 0.6435
  diverged: false
- airspeed_mps: 18.41
  altitude_dev_m: 0.0675
  airspeed_err_mps: 0.0041
  alpha_max_rad: 0.0195
  throttle: 0.6625
  diverged: false
- airspeed_mps: 18.91
  altitude_dev_m: 0.0712
  airspeed_err_mps: 0.0047
  alpha_max_rad: 0.0187
  throttle: 0.6816
  diverged: false
- airspeed_mps: 19.41
  altitude_dev_m: 0.0746
  airspeed_err_mps: 0.0054
  alpha_max_rad: 0.018
  throttle: 0.7009
  diverged: false
- airspeed_mps: 19.91
  altitude_dev_m: 0.0778
  airspeed_err_mps: 0.0061
  alpha_max_rad: 0.0173
  throttle: 0.7202
  diverged: false
- airspeed_mps: 20.41
  altitude_dev_m: 0.0807
  airspeed_err_mps: 0.0069
  alpha_max_rad: 0.0166
  throttle: 0.7396
  diverged: false
- airspeed_mps: 20.91
  altitude_dev_m: 0.0834
  airspeed_err_mps: 0.0077
  alpha_max_rad: 0.016
  throttle: 0.7591
  diverged: false
- airspeed_mps: 21.41
  altitude_dev_m: 0.0859
  airspeed_err_mps: 0.0086
  alpha_max_rad: 0.0153
  throttle: 0.7787
  diverged: false
- airspeed_mps: 21.91
  altitude_dev_m: 0.0882
  airspeed_err_mps: 0.0095
  alpha_max_rad: 0.0147
  throttle: 0.7984
  diverged: false
- airspeed_mps: 22.41
  altitude_dev_m: 0.0903
  airspeed_err_mps: 0.0105
  alpha_max_rad: 0.0141
  throttle: 0.8182
  diverged: false
- airspeed_mps: 22.91
  altitude_dev_m: 0.0923
  airspeed_err_mps: 0.0118
  alpha_max_rad: 0.0135
  throttle: 0.8384
  diverged: false
- airspeed_mps: 23.41
  altitude_dev_m: 0.0941
  airspeed_err_mps: 0.0131
  alpha_max_rad: 0.0129
  throttle: 0.8587
  diverged: false
- airspeed_mps: 23.91
  altitude_dev_m: 0.0959
  airspeed_err_mps: 0.0145
  alpha_max_rad: 0.0124
  throttle: 0.8791
  diverged: false
- airspeed_mps: 24.41
  altitude_dev_m: 0.0975
  airspeed_err_mps: 0.0158
  alpha_max_rad: 0.0118
  throttle: 0.8996
  diverged: false
- airspeed_mps: 24.91
  altitude_dev_m: 0.099
  airspeed_err_mps: 0.0173
  alpha_max_rad: 0.0113
  throttle: 0.9202
  diverged: false
- airspeed_mps: 25.41
  altitude_dev_m: 0.1003
  airspeed_err_mps: 0.0188
  alpha_max_rad: 0.0108
  throttle: 0.9409
  diverged: false
- airspeed_mps: 25.91
  altitude_dev_m: 0.1016
  airspeed_err_mps: 0.0203
  alpha_max_rad: 0.0103
  throttle: 0.9617
  diverged: false
- airspeed_mps: 26.41
  altitude_dev_m: 0.1028
  airspeed_err_mps: 0.0219
  alpha_max_rad: 0.0098
  throttle: 0.9825
  diverged: false
