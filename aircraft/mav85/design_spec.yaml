# Design choices for the mav85 autopilot (inputs of cosim design mav85).
# These are engineering choices, not measurements; the margins they give are printed by the
# design command and recorded in autopilot.yaml.
rate_hz: 120            # >= 120 Hz: at 60 Hz turn radii of an 85 g aircraft were 6-15 % off
cruise_mps: 13.41       # the thesis's cruise speed
altitude_m: 350.0       # design altitude above sea level (300 m ground + 50 m)
roll_rate_wc_rps: 20.0  # roll-rate loop: near the 25 ms servo's corner (40 rad/s) less the frame delays
roll_wc_rps: 10.0       # bank loop
beta_wc_rps: 3.0
course_wc_rps: 1.0      # 10x below the bank loop
                        # the roll loop limit-cycled in the shared notes' experiments)
course_zero_ratio: 6.0
pitch_rate_wc_rps: 20.0 # as the roll-rate loop: the same servo
pitch_wc_rps: 3.0       # a soft pitch-attitude loop: in a 90 deg heading step the nose drops
                        # as the bank builds, and a stiffer loop pulls alpha past the stall
                        # protection threshold (8 rad/s, 200 deg/s: 11.9 deg against 10.2)
alt_wc_rps: 1.5         # holds altitude through a roll-in to 74 deg within 1 m
speed_wc_rps: 1.5       # throttle: ESC 20 ms and propeller 63 ms lags are in the design model
pi_zero_ratio: 5.0
max_bank_deg: 74.0      # never bank beyond this (the thesis flew 72-74 deg at load factor ~3)
alpha_margin: 0.75      # trimmed turn angle of attack at most 75 % of the stall angle
pitch_limit_deg: 25.0
alt_err_limit_m: 5.0
stall_alpha_rad: 0.2375 # (CLmax - CL0) / CLalpha of mav85.xml
bank_rate_dps: 120.0    # roll-in no faster than this: the pitch loop must keep up
max_yaw_kd: 0.3         # rad rudder per rad/s yaw rate: the search bound of the yaw damper
plan_turn_radius_m: 6.5 # the planners' min_turn_radius_m of s1-s5 (the thesis's design radius):
                        # the guidance design's turn (70.5 deg at cruise), an input, not measured
