# Thesis scenario 2 (Chapter 4, Figures 10-12; Appendix D, "Scenario 2").
# Legible in Appendix D: uav2 at (5, 10) with velocity (2, 9.25) m/s; targets; the zone.
# RECONSTRUCTED (uav1): its row reads only "10". Targets and zone are symmetric about the
# diagonal x = y, and s4 (fully legible) mirrors its two UAVs about it; uav1 is taken as
# uav2's mirror image: position (10, 5) (consistent with the legible "10"), velocity
# (9.25, 2) m/s (speed 9.46 m/s). The decoupled planner's cost is then 59.5 m against
# Table 3's partial 59.8 m.
name: s2
description: "Thesis scenario 2 (uav1 reconstructed)"
battlefield: [0, 0, 50, 50]
origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [10, 5], velocity: [9.25, 2]}
  - {id: uav2, position: [5, 10], velocity: [2, 9.25]}
targets:
  - {id: targ1, position: [30, 27], value: 100}
  - {id: targ2, position: [27, 30], value: 100}
nfz:
  - {id: nfz1, center: [19, 19], radius_m: 3}
threats:
  - {id: thr1, position: [55, 55], range_m: 4, pok: 0.0}
