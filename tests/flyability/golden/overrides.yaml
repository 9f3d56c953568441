# Suite overrides: where the flyability suite flies a case differently from its scenario
# file, and why. Each `why` is written into the case's golden file and shown on failure.
m1-combined:
  why: >-
    Replans by the decoupled planner: the combined planner's first plan is flown, and the
    mission's 30-odd replans use the decoupled planner. With combined replans the case takes
    minutes on 2 cores (each solve of m1's improved MILP takes about 15 s).
  scenario: {mission: {replan_planner: decoupled}}
