# h1-walk under the HumanoidBench protocol: iLQG on the shaped cost (1 m/s forward), one plan
# every 10 physics steps, lockstep.
task: walk
protocol: humanoidbench
planner: ilqg
cost: shaped
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
