generated_by: python -m cosim.flight.guidance_design mav85
note: generated from the autopilot design; do not edit by hand
l1:
  period_s: 2.317268697
  damping: 0.7071067812
  preview_ahead_s: 0.1116693657
  preview_window_s: 0.37
design:
  cruise_mps: 13.41
  l1_at_cruise_m: 6.994
  roll_lag_s: 0.0394
  turn_rate_delay_s: 0.1117
  delay_s: 0.025
  guidance_hz: 40.0
  phase_margin_deg: 50.0
  gain_margin_db: 20.32
  crossover_rps: 4.166
  stable: true
  roll_in_bank_deg: 74.0
