# h1-stand under the HumanoidBench protocol: iLQG on the shaped cost, one plan every 10 physics
# steps (the benchmark's 50 Hz control rate), lockstep (deterministic).
task: stand
protocol: humanoidbench
planner: ilqg
cost: shaped
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
