# h1-push under the HumanoidBench protocol: predictive sampling on the shaped cost (1 s horizon,
# 10 candidates, 3 cubic knots), one plan every 10 physics steps, lockstep.
# 5 sampling iterations per plan, as in the paper's Table 2: with 1 the robot falls within 1.5 s
# and never touches the box (docs/research/push.md). Budget: 5 × ~45 ms of 2 shared cores per
# 20 ms of sim, i.e. ~0.1× real time here.
# Two changes from the paper's table (docs/research/push.md, attempts 3 and 4):
# - goal_distance.p 0.03 (SmoothAbs, table 0.1): with 0.1 the term is nearly flat over the last
#   10 cm and the box stalled 8–9 cm from the target (seed 3, most failing realtime runs);
# - goal.hand_offset 0.1 (table: 0, the hands at the box centre): the hands aim 10 cm behind the
#   box as seen from the target, so that a target nearer than the box is pulled and one to the
#   side pushed from the other side — the two failure modes of re-spawned targets.
# Seeds 0–5: the table 5 of 6 (median 967.0); p 0.03 6 of 6 (median 984.8); both 6 of 6
# (992.5 969.1 978.1 961.1 977.7 979.0, median 977.9, in 32–331 steps; scored with the box read
# from qpos after the step as HumanoidBench reads it — before that fix 992.4 and 961.0).
task: push
protocol: humanoidbench
planner: sampling
cost: shaped
cost_parameters:
  goal_distance.p: 0.03
  goal.hand_offset: 0.1
clock: lockstep
plan_every: 10
iterations: 5
seed: 0
