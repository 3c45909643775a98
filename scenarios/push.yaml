# h1-push under the HumanoidBench protocol: predictive sampling on the shaped cost (1 s horizon,
# 10 candidates, 3 cubic knots), one plan every 10 physics steps, lockstep.
task: push
protocol: humanoidbench
planner: sampling
cost: shaped
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
