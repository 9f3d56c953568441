generated_by: cosim design zagi
note: generated from the autopilot design; do not edit by hand
l1:
  period_s: 5.676519413
  damping: 0.7071067812
  preview_ahead_s: 0.3339181719
  preview_exit_s: 0.371845972
  preview_window_s: 0.5306647172
  preview_hold_gain: 1.01213932
design:
  cruise_mps: 18.0
  l1_at_cruise_m: 22.998
  roll_lag_s: 0.1334
  turn_entry_delay_s: 0.3339
  turn_exit_delay_s: 0.3718
  turn_hold_gain: 1.0121
  delay_s: 0.025
  guidance_hz: 40.0
  phase_margin_deg: 50.0
  gain_margin_db: 27.4
  crossover_rps: 1.684
  stable: true
  plan_turn_radius_m: 30.0
  roll_in_bank_deg: 47.76
