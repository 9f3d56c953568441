# Thesis scenario 5 (Chapter 4, Figures 19-21; Appendix D, "Scenario 5").
# Legible in Appendix D: uav2 at (12, 6) with velocity (13, 0) m/s; targets; the zone.
# RECONSTRUCTED (uav1): its whole row is illegible. As in s4, uav1 is taken as uav2's mirror
# image about the diagonal x = y (the targets and zone are symmetric about it): position
# (6, 12), velocity (0, 13) m/s. The decoupled planner's cost is then 55.3 m against
# Table 3's partial 55.6 m.
name: s5
description: "Thesis scenario 5 (uav1 reconstructed)"
battlefield: [0, 0, 50, 50]
origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [6, 12], velocity: [0, 13]}
  - {id: uav2, position: [12, 6], velocity: [13, 0]}
targets:
  - {id: targ1, position: [30, 27], value: 100}
  - {id: targ2, position: [27, 30], value: 100}
nfz:
  - {id: nfz1, center: [19, 19], radius_m: 3}
threats:
  - {id: thr1, position: [55, 55], range_m: 4, pok: 0.0}
