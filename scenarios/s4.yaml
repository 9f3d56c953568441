# Thesis scenario 4 (Chapter 4, Figures 16-18; Appendix D, "Scenario 4").
# Every value is legible in Appendix D: nothing here is reconstructed.
name: s4
description: "Thesis scenario 4: two UAVs, two targets, one circular no-fly zone"
battlefield: [0, 0, 50, 50]
origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [20.5, 15], velocity: [13.41, 0]}
  - {id: uav2, position: [15, 20.5], velocity: [0, 13.41]}
targets:
  - {id: targ1, position: [30, 27], value: 100}
  - {id: targ2, position: [27, 30], value: 100}
nfz:
  # The combined (thesis) formulation replaces this circle by Appendix D's three inscribed
  # rectangles (nfz1 16.4 17.5 21.6 20.5, nfz2 17.5 16.4 20.5 21.6, nfz3 16.88 16.88 21.12 21.12).
  - {id: nfz1, center: [19, 19], radius_m: 3}
threats:
  # POK 0 and outside the field: it shapes the Voronoi roadmap but costs nothing (Chapter 4.1).
  - {id: thr1, position: [55, 55], range_m: 4, pok: 0.0}
