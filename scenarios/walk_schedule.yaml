# h1-walk, extended protocol: 24 s with goals that change on a schedule (issue 4) — 1 m/s along
# world x, then 0.6 m/s at 30° to the left, then 1 m/s along x again. The task manager scores each
# step against the goal in force (HumanoidBench's move factor, read along the goal direction) and
# tells the planner of every change; the planner plans for it from the next state on. Planner and
# cost as scenarios/walk.yaml, except that the schedule owns goal.speed and goal.direction, so the
# planner's aim above the commanded speed is goal.speed_offset (walk.yaml: 1.15 for 1 m/s).
task: walk
protocol: extended
episode_seconds: 24
planner: ilqg
cost: shaped
cost_parameters:
  weight.walk: 40
  walk.p: 0.2
  walk.q: 2
  weight.face_forward: 10
  face_forward.p: 0.2
  face_forward.q: 2
  goal.speed_offset: 0.15
  weight.control: 1.0
walk_schedule:
  - {at: 0, speed: 1.0, direction: 0}
  - {at: 8, speed: 0.6, direction: 30}
  - {at: 16, speed: 1.0, direction: 0}
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
