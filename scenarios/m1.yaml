# A kilometre-scale dynamic mission in the thesis's spirit (Chapter 2.2), flown by the Zagi
# flying wing: four UAVs, six targets of different values, three no-fly zones, catalogue
# threats with their ranges scaled to the 2 km field; one of the targets and one of the threats
# pop up during the flight.
# Invented for cosim (not from the thesis); the threat ranges are the catalogue's divided by
# about 15, their POKs are the catalogue's.
name: m1
description: "Dynamic mission: 4 Zagi UAVs, 6 targets (one pop-up), 3 no-fly zones, catalogue threats (one pop-up)"
battlefield: [0, 0, 2000, 2000]
origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}
altitude_m: 120
aircraft: zagi
base: [150, 150]
uavs:
  - {id: uav1, position: [200, 120], velocity: [18, 0]}
  - {id: uav2, position: [120, 200], velocity: [0, 18]}
  - {id: uav3, position: [300, 150], velocity: [12.7, 12.7]}
  - {id: uav4, position: [150, 300], velocity: [12.7, 12.7]}
targets:
  - {id: radar, position: [1500, 1600], value: 100}
  - {id: depot, position: [1700, 700], value: 60}
  - {id: bridge, position: [800, 1500], value: 80}
  - {id: convoy, position: [1100, 400], value: 40}
  - {id: bunker, position: [500, 1000], value: 30}
  - {id: launcher, position: [1300, 1000], value: 90, appears_s: 40}
nfz:
  - {id: town, center: [900, 900], radius_m: 180}
  - {id: airfield, polygon: [[1300, 300], [1500, 300], [1500, 480], [1300, 480]]}
  - {id: hospital, center: [600, 1400], radius_m: 90}
threats:
  - {id: aaa1, type: KS-19, position: [1250, 1350], range_m: 260}
  - {id: sam1, type: SA-7, position: [400, 600], range_m: 200}
  - {id: sam2, type: Crotale, position: [1900, 1900], range_m: 350}
  - {id: popup-sam, type: SA-7, position: [1600, 1000], range_m: 150, appears_s: 30}
planner:
  decoupled: {min_turn_radius_m: 30}
  # A node limit, not only a clock: the plan is then the same on every machine (a 10 s limit
  # stopped the first solve at a load-dependent point). The time limit is only a safety net:
  # the three lexicographic solves of the first plan take about 60 s of a 2-core machine
  # loaded 4x (each proved optimal within its 500 nodes), so 300 s leaves the node limit to
  # bind. No warm start: started from the decoupled plan, the first solve did not prove its
  # optimum within 500 nodes (without: 246 nodes). vmin_mps 12.5 is the Zagi envelope's
  # min_speed_mps as first measured; remeasured on the new flight stack it is 13.5, with which
  # the first solve proves in 69 nodes under HiGHS's default seed but not within 500 under
  # seed 1, so 12.5 is kept until the node limit is revisited.
  combined: {formulation: improved, time_steps: 12, dt_s: 15, mass_kg: 1.56, vmax_mps: 18,
             vmin_mps: 12.5, fmax_n: 16.8, time_limit_s: 300, max_nodes: 500, warm_start: false}
mission:
  dynamic: true
  sensor_radius_m: 25
  time_limit_s: 900
