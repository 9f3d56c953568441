# Design choices for the zagi autopilot (inputs of cosim design zagi).
# Engineering choices, not measurements; the margins they give are printed by the design
# command and recorded in autopilot.yaml.
rate_hz: 100            # a 1.5 kg wing's fastest mode (roll, about 8 rad/s open loop) is far
                        # slower than mav85's; 100 Hz keeps the loops' ZOH lag small
cruise_mps: 18.0        # mid of the 15-25 m/s class of kilometre-scale missions
altitude_m: 400.0       # design altitude above sea level
roll_rate_wc_rps: 12.0  # the 40 ms standard servo (corner 25 rad/s) and the frame delays
roll_wc_rps: 5.0
beta_wc_rps: 1.0        # unused: no rudder
max_yaw_kd: 0.0         # unused: no rudder
course_wc_rps: 0.4      # 12.5x below the bank loop
course_zero_ratio: 6.0
pitch_rate_wc_rps: 10.0
pitch_wc_rps: 3.0
alt_wc_rps: 0.5
speed_wc_rps: 0.5
pi_zero_ratio: 5.0
bank_rate_dps: 90.0
max_bank_deg: 50.0      # a foam wing for long legs: gentle turns
alpha_margin: 0.45      # of Beard's blending angle 0.4712 rad: about 12 deg, a plausible
                        # stall of a reflexed foam wing (Beard's blend keeps lift to 27 deg)
pitch_limit_deg: 20.0
alt_err_limit_m: 10.0
stall_alpha_rad: 0.4712 # Beard's alpha0 (blending angle) for the Zagi
plan_turn_radius_m: 30.0 # the planners' min_turn_radius_m of m1: the guidance design's turn
                         # (47.8 deg at cruise), an input, not measured
