# Suite overrides: where the flyability suite flies a case differently from its scenario
# file, and why. Each `why` is written into the case's golden file and shown on failure.
m1-combined:
  why: >-
    Replans by the decoupled planner: the combined planner's first plan is flown, and the
    mission's 30-odd replans use the decoupled planner. With combined replans the case took
    206 s on 2 cores (each solve may run to its 10 s time limit; 11 of 34 did, 4 of them
    without a plan).
  scenario: {mission: {replan_planner: decoupled}}
  not_reproducible: >-
    the combined planner stops m1's first solve at its 10 s wall-clock time limit, so the
    plan depends on the machine's speed and load: four runs of `cosim plan scenarios/m1.yaml
    --planner combined` on this 2-core machine gave cost 7095 m, 4722 m and twice no plan
    within 10 s.
