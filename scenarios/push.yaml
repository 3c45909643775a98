# h1-push under the HumanoidBench protocol: predictive sampling on the shaped cost (1 s horizon,
# 10 candidates, 3 cubic knots), one plan every 10 physics steps, lockstep.
# 5 sampling iterations per plan, as in the paper's Table 2: with 1 the robot falls within 1.5 s
# and never touches the box (docs/research/push.md). Budget: 5 × ~45 ms of 2 shared cores per
# 20 ms of sim, i.e. ~0.1× real time here.
# One parameter changed from the paper's table: goal_distance.p 0.03 (SmoothAbs, table 0.1). With
# 0.1 the term is nearly flat over the last 10 cm and the box stalled 8–9 cm from the target
# (seed 3 in lockstep, most failing realtime runs): seeds 0–5 went from 5 of 6 successes (median
# 967.0) to 6 of 6 (983.1 990.9 984.4 968.6 985.2 976.7, median 984.8), each in 65–133 steps
# (docs/research/push.md, attempt 3; docs/research/realtime.md, P9).
task: push
protocol: humanoidbench
planner: sampling
cost: shaped
cost_parameters:
  goal_distance.p: 0.03
clock: lockstep
plan_every: 10
iterations: 5
seed: 0
