generated_by: cosim envelope zagi
note: measured in JSBSim under the autopilot; do not edit by hand
cruise_mps: 18.0
min_speed_mps: 12.5
max_speed_mps: 28.0
bank_limit_deg: 50.0
min_turn_radius_m: 27.905
climb_mps: 4.255
rate_hz: 100.0
turn_table:
- bank_deg: 20.0
  radius_m: 91.945
  formula_radius_m: 90.742
  altitude_dev_m: 0.158
  airspeed_dev_mps: 0.01
  mean_bank_deg: 20.04
  held: true
- bank_deg: 30.0
  radius_m: 57.815
  formula_radius_m: 57.205
  altitude_dev_m: 0.345
  airspeed_dev_mps: 0.023
  mean_bank_deg: 30.11
  held: true
- bank_deg: 40.0
  radius_m: 39.702
  formula_radius_m: 39.361
  altitude_dev_m: 0.557
  airspeed_dev_mps: 0.039
  mean_bank_deg: 40.2
  held: true
- bank_deg: 50.0
  radius_m: 27.905
  formula_radius_m: 27.713
  altitude_dev_m: 0.755
  airspeed_dev_mps: 0.051
  mean_bank_deg: 50.3
  held: true
level_flight:
- airspeed_mps: 12.0
  altitude_dev_m: 1.0572
  airspeed_err_mps: 0.0851
  alpha_max_rad: 0.2091
  throttle: 0.4726
  diverged: false
- airspeed_mps: 12.5
  altitude_dev_m: 0.3972
  airspeed_err_mps: 0.026
  alpha_max_rad: 0.1911
  throttle: 0.4821
  diverged: false
- airspeed_mps: 13.0
  altitude_dev_m: 0.2869
  airspeed_err_mps: 0.017
  alpha_max_rad: 0.1734
  throttle: 0.4928
  diverged: false
- airspeed_mps: 13.5
  altitude_dev_m: 0.2079
  airspeed_err_mps: 0.0109
  alpha_max_rad: 0.1579
  throttle: 0.5037
  diverged: false
- airspeed_mps: 14.0
  altitude_dev_m: 0.1493
  airspeed_err_mps: 0.006
  alpha_max_rad: 0.1443
  throttle: 0.5159
  diverged: false
- airspeed_mps: 14.5
  altitude_dev_m: 0.1045
  airspeed_err_mps: 0.0035
  alpha_max_rad: 0.1324
  throttle: 0.5287
  diverged: false
- airspeed_mps: 15.0
  altitude_dev_m: 0.0705
  airspeed_err_mps: 0.0017
  alpha_max_rad: 0.1217
  throttle: 0.5421
  diverged: false
- airspeed_mps: 15.5
  altitude_dev_m: 0.0444
  airspeed_err_mps: 0.0008
  alpha_max_rad: 0.1122
  throttle: 0.5561
  diverged: false
- airspeed_mps: 16.0
  altitude_dev_m: 0.0252
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.1037
  throttle: 0.5703
  diverged: false
- airspeed_mps: 16.5
  altitude_dev_m: 0.0114
  airspeed_err_mps: 0.0
  alpha_max_rad: 0.096
  throttle: 0.585
  diverged: false
- airspeed_mps: 17.0
  altitude_dev_m: 0.0023
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.089
  throttle: 0.6003
  diverged: false
- airspeed_mps: 17.5
  altitude_dev_m: 0.0024
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.0827
  throttle: 0.6156
  diverged: false
- airspeed_mps: 18.5
  altitude_dev_m: 0.0009
  airspeed_err_mps: 0.0001
  alpha_max_rad: 0.0715
  throttle: 0.647
  diverged: false
- airspeed_mps: 19.0
  altitude_dev_m: 0.0044
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.0667
  throttle: 0.6633
  diverged: false
- airspeed_mps: 19.5
  altitude_dev_m: 0.0126
  airspeed_err_mps: 0.0002
  alpha_max_rad: 0.0622
  throttle: 0.6798
  diverged: false
- airspeed_mps: 20.0
  altitude_dev_m: 0.0233
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.0582
  throttle: 0.6963
  diverged: false
- airspeed_mps: 20.5
  altitude_dev_m: 0.0364
  airspeed_err_mps: 0.0003
  alpha_max_rad: 0.0545
  throttle: 0.7129
  diverged: false
- airspeed_mps: 21.0
  altitude_dev_m: 0.0515
  airspeed_err_mps: 0.0004
  alpha_max_rad: 0.0511
  throttle: 0.7295
  diverged: false
- airspeed_mps: 21.5
  altitude_dev_m: 0.0684
  airspeed_err_mps: 0.0008
  alpha_max_rad: 0.048
  throttle: 0.7468
  diverged: false
- airspeed_mps: 22.0
  altitude_dev_m: 0.0871
  airspeed_err_mps: 0.0011
  alpha_max_rad: 0.0451
  throttle: 0.7642
  diverged: false
- airspeed_mps: 22.5
  altitude_dev_m: 0.1073
  airspeed_err_mps: 0.0015
  alpha_max_rad: 0.0425
  throttle: 0.7816
  diverged: false
- airspeed_mps: 23.0
  altitude_dev_m: 0.1289
  airspeed_err_mps: 0.0019
  alpha_max_rad: 0.0402
  throttle: 0.7991
  diverged: false
- airspeed_mps: 23.5
  altitude_dev_m: 0.1519
  airspeed_err_mps: 0.0024
  alpha_max_rad: 0.038
  throttle: 0.8167
  diverged: false
- airspeed_mps: 24.0
  altitude_dev_m: 0.1762
  airspeed_err_mps: 0.0029
  alpha_max_rad: 0.036
  throttle: 0.8344
  diverged: false
- airspeed_mps: 24.5
  altitude_dev_m: 0.2015
  airspeed_err_mps: 0.0034
  alpha_max_rad: 0.0342
  throttle: 0.8521
  diverged: false
- airspeed_mps: 25.0
  altitude_dev_m: 0.2278
  airspeed_err_mps: 0.0039
  alpha_max_rad: 0.0325
  throttle: 0.8699
  diverged: false
- airspeed_mps: 25.5
  altitude_dev_m: 0.2551
  airspeed_err_mps: 0.0045
  alpha_max_rad: 0.031
  throttle: 0.8878
  diverged: false
- airspeed_mps: 26.0
  altitude_dev_m: 0.2833
  airspeed_err_mps: 0.0052
  alpha_max_rad: 0.0296
  throttle: 0.9058
  diverged: false
- airspeed_mps: 26.5
  altitude_dev_m: 0.3122
  airspeed_err_mps: 0.0061
  alpha_max_rad: 0.0283
  throttle: 0.9241
  diverged: false
- airspeed_mps: 27.0
  altitude_dev_m: 0.3418
  airspeed_err_mps: 0.0069
  alpha_max_rad: 0.0271
  throttle: 0.9426
  diverged: false
- airspeed_mps: 27.5
  altitude_dev_m: 0.3722
  airspeed_err_mps: 0.0078
  alpha_max_rad: 0.0261
  throttle: 0.9611
  diverged: false
- airspeed_mps: 28.0
  altitude_dev_m: 0.4031
  airspeed_err_mps: 0.0088
  alpha_max_rad: 0.0251
  throttle: 0.9796
  diverged: false
- airspeed_mps: 28.5
  altitude_dev_m: 0.4349
  airspeed_err_mps: 0.016
  alpha_max_rad: 0.0242
  throttle: 0.9981
  diverged: false
