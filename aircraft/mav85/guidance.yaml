generated_by: cosim design mav85
note: generated from the autopilot design; do not edit by hand
l1:
  period_s: 2.534799833
  damping: 0.7071067812
  preview_ahead_s: 0.2293260024
  preview_exit_s: 0.1551768727
  preview_window_s: 0.5873519608
  preview_hold_gain: 1.146916251
design:
  cruise_mps: 13.41
  l1_at_cruise_m: 7.651
  roll_lag_s: 0.0455
  turn_entry_delay_s: 0.2293
  turn_exit_delay_s: 0.1552
  turn_hold_gain: 1.1469
  delay_s: 0.025
  guidance_hz: 40.0
  phase_margin_deg: 50.0
  gain_margin_db: 20.99
  crossover_rps: 3.803
  stable: true
  plan_turn_radius_m: 6.5
  roll_in_bank_deg: 70.48
