# h1-walk under the HumanoidBench protocol with the paper's shaped cost exactly as its table has it
# (docs/research/walk.md: ≈ 0.3 m/s, score ≈ 345–380): iLQG, one plan every 10 physics steps, lockstep.
task: walk
protocol: humanoidbench
planner: ilqg
cost: shaped
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
