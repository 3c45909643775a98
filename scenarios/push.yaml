# h1-push under the HumanoidBench protocol: predictive sampling on the shaped cost (1 s horizon,
# 10 candidates, 3 cubic knots), one plan every 10 physics steps, lockstep.
# 5 sampling iterations per plan, as in the paper's Table 2: with 1 the robot falls within 1.5 s
# and never touches the box (docs/research/push.md). Budget: 5 × ~45 ms of 2 shared cores per
# 20 ms of sim, i.e. ~0.1× real time here; seeds 0–5: 5 of 6 succeed, median 967.
task: push
protocol: humanoidbench
planner: sampling
cost: shaped
clock: lockstep
plan_every: 10
iterations: 5
seed: 0
