# Thesis scenario 1 (Chapter 4, Figures 7-9; Appendix D, "Scenario 1").
# Legible in Appendix D: uav2 at (12, 17) with velocity (5, 3) m/s; targets; the zone.
# RECONSTRUCTED (uav1): its row reads only "15 ... 14", taken as position (15, 14). Its
# velocity is illegible; (13.41, 0) m/s (full speed east, as s4's uav1) is a guess that does not
# affect the decoupled cost (the planner, like the thesis, ignores the initial heading). With
# these values the decoupled planner's cost is 40.3 m against Table 3's partial 41.5 m (the
# brief's tolerance is 1.5 m); no other reading of the fragments was needed.
name: s1
description: "Thesis scenario 1 (uav1 partly reconstructed)"
battlefield: [0, 0, 50, 50]
origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [15, 14], velocity: [13.41, 0]}
  - {id: uav2, position: [12, 17], velocity: [5, 3]}
targets:
  - {id: targ1, position: [30, 27], value: 100}
  - {id: targ2, position: [27, 30], value: 100}
nfz:
  - {id: nfz1, center: [19, 19], radius_m: 3}
threats:
  - {id: thr1, position: [55, 55], range_m: 4, pok: 0.0}
