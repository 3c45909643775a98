# h1-stand under the HumanoidBench protocol: iLQG on the shaped cost, one plan every 10 physics
# steps (the benchmark's 50 Hz control rate), lockstep (deterministic).
# The planner plans on a conservative model, 5 kg heavier at the torso with every servo 8 % weaker
# than the shipped scene (planner_model; the sim keeps the scene): on the shipped plant the same
# scores (seeds 0-5 median 950.7 against 947.0), and a plant 10 kg heavier with servos 15 % weaker
# no longer sinks (seed 1: 941.6 where the nominal model's planner collapsed to 630.7; median
# 945.2). docs/research/robustness.md, attempt S1.
# The posture term (weight 0.3, the table's 0.025) pulls the joints back to the home pose: pushed
# (20 N s every 4-8 s for 60 s) a robot no longer sinks into a crouch it never rises from (6 of 6
# up, lowest pelvis 0.95 m, where 1 of 6 sank with 0.025); seeds 0-5 median 953.1 (min 946.5),
# 10 kg and servos -15 %: 945.4 (min 938.1). Attempt S2.
task: stand
protocol: humanoidbench
planner: ilqg
cost: shaped
cost_parameters:
  weight.posture: 0.3
clock: lockstep
plan_every: 10
iterations: 1
seed: 0
planner_model:
  payload: {body: torso_link, mass: 5, pos: [0, 0, 0]}
  servo_gain_scale: {all: 0.92}
