# Thesis scenario 3 (Chapter 4, Figures 13-15; Appendix D, "Scenario 3").
# Legible in Appendix D: uav2 at (12, 18), x-velocity 1 m/s; targets; the zone.
# RECONSTRUCTED: uav2's y-velocity (printed as "%") and all of uav1's row. As in s4, uav1 is
# taken as uav2's mirror image about the diagonal x = y (the targets and zone are symmetric
# about it): uav1 at (18, 12); uav2's y-velocity 9 m/s and uav1's velocity (9, 1) m/s
# (speed 9.06 m/s). The velocities do not affect the decoupled cost (the initial heading is
# ignored, as in the thesis). The decoupled planner's cost is 38.4 m against Table 3's
# partial 38.4 m.
name: s3
description: "Thesis scenario 3 (uav1 and a velocity component reconstructed)"
battlefield: [0, 0, 50, 50]
origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [18, 12], velocity: [9, 1]}
  - {id: uav2, position: [12, 18], velocity: [1, 9]}
targets:
  - {id: targ1, position: [30, 27], value: 100}
  - {id: targ2, position: [27, 30], value: 100}
nfz:
  - {id: nfz1, center: [19, 19], radius_m: 3}
threats:
  - {id: thr1, position: [55, 55], range_m: 4, pok: 0.0}
