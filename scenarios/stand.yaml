# h1-stand under the HumanoidBench protocol: iLQG on the shaped cost, one plan every 10 physics
# steps (the benchmark's 50 Hz control rate), lockstep (deterministic).
# The planner plans on a conservative model, 5 kg heavier at the torso with every servo 8 % weaker
# than the shipped scene (planner_model; the sim keeps the scene): on the shipped plant the same
# scores (seeds 0-5 median 950.7 against 947.0), and a plant 10 kg heavier with servos 15 % weaker
# no longer sinks (seed 1: 941.6 where the nominal model's planner collapsed to 630.7; median
# 945.2). docs/research/robustness.md, attempt S1.
task: stand
protocol: humanoidbench
planner: ilqg
cost: shaped
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
planner_model:
  payload: {body: torso_link, mass: 5, pos: [0, 0, 0]}
  servo_gain_scale: {all: 0.92}
