# h1-walk under the HumanoidBench protocol: iLQG on the shaped cost, one plan every 10 physics
# steps, one iteration per plan, lockstep. The cost is the paper's table except four documented
# parameter changes (docs/research/walk.md, attempts A13, A14, B6):
# - walk: the table's SmoothAbs2(0.5, 3) is nearly flat within ±0.3 of the goal, so weight 1
#   leaves the robot at ≈ 0.3 m/s where HumanoidBench's move factor wants ≥ 1 m/s;
#   SmoothAbs2(0.2, 2) (≈ |x| beyond 0.2) with weight 40 makes it walk.
# - face_forward: same flat norm; with the strong walk term the heading wandered and the x speed
#   collapsed for seconds, so SmoothAbs2(0.2, 2) with weight 10.
# - goal.speed 1.15: the planner's target only; the reward still wants 1 m/s. At goal 1 the gait
#   settled at ≈ 0.95 m/s (move factor < 1); at 1.15 it settles at 1.10–1.13 m/s (move ≈ 0.995).
# - weight.control 1.0 (table 0.1): keeping the position targets near home lowers the actuator
#   forces HumanoidBench's small_control scores (≈ 0.85 → ≈ 0.90 while walking) and the sideways
#   drift (|vy| 0.5–1.2 → mostly < 0.4 m/s).
# Measured (walk_probe, 20 s, seeds 0–5): 886.3 877.5 884.1 872.8 881.5 875.6, median 879.5,
# no fall; `hbmpc run` gives the same scores, smoothness 3.2–3.8. scenarios/walk_paper.yaml keeps
# the table unchanged.
task: walk
protocol: humanoidbench
planner: ilqg
cost: shaped
cost_parameters:
  weight.walk: 40
  walk.p: 0.2
  walk.q: 2
  weight.face_forward: 10
  face_forward.p: 0.2
  face_forward.q: 2
  goal.speed: 1.15
  weight.control: 1.0
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
