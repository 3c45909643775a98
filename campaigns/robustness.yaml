# Issue 19's robustness study: Stand, Walk and Push as shipped (scenarios/TASK.yaml in lockstep,
# scenarios/TASK_realtime.yaml in real time), each perturbation of the sim's plant or of the loop
# varied alone from the shipped value (the planner always plans on the shipped scene), 3 seeds,
# 10 s episodes (HumanoidBench's protocol cut to 500 rewards; Push still ends on success). The
# report's Robustness section gives falls, successes and median score against each magnitude, one
# line per task and clock, with one plot per perturbation (robustness_<name>.png).
#
# 360 runs: 18 unperturbed (6 scenarios x 3 seeds; they stand at every sweep's nominal, so they
# run once), friction 5 x 18, payload 4 x 18, servo gains 4 x 18, random pushes 4 x 18 and the
# plan delay 4 x 9 (lockstep only: a realtime run has the latency the machine gives it).
# Runtime on 2 idle cores, --jobs 1 (the default there; a realtime run needs the cores to itself),
# scaled from a lockstep Walk 20 s run taking ~30 s wall: per seed and magnitude about 18 s for
# lockstep Stand and Walk, 15-60 s for lockstep Push (5 sampling iterations per plan, ~0.1x real
# time until the box arrives) and 13 s for each realtime run — about 2 h 10 min in all; four
# machines with --shard I/4 about 35 min each:
#
#   build/bin/hbmpc eval campaigns/robustness.yaml --out out/robustness
#   build/bin/hbmpc eval campaigns/robustness.yaml --out out/robustness_I --shard I/4   # I = 1..4
#   build/bin/hbmpc eval campaigns/robustness.yaml --out out/robustness --merge out/robustness_1 \
#       out/robustness_2 out/robustness_3 out/robustness_4
#
# More seeds: grow the seed axis; run ids stay the same, so the done runs are kept.
name: robustness
axes:
  base: [../scenarios/stand.yaml, ../scenarios/walk.yaml, ../scenarios/push.yaml,
         ../scenarios/stand_realtime.yaml, ../scenarios/walk_realtime.yaml,
         ../scenarios/push_realtime.yaml]
  seed: [0, 1, 2]
set:
  episode_seconds: 10
sweeps:
  # Every robot contact's sliding coefficient (plant/README.md; the shipped scene's is 1).
  friction:
    key: plant.friction
    values: [0.8, 0.6, 0.5, 0.4, 0.3]
    nominal: 1.0
  # A point mass at the torso link's origin (kg).
  payload:
    key: plant.payload.mass
    values: [5, 10, 15, 20]
    nominal: 0
    set: {plant.payload.body: torso_link}
  # Every servo's kp and kv together.
  servo_gains:
    key: plant.servo_gain_scale.all
    values: [0.7, 0.85, 1.15, 1.3]
    nominal: 1.0
  # Horizontal pushes on the pelvis of the given impulse (N s) over 0.1 s, every 3-5 s (seeded
  # directions and times): 2 or 3 per 10 s episode.
  push:
    key: random_pushes.impulse
    values: [10, 20, 40, 60]
    nominal: 0
    set: {random_pushes.every: [3, 5], random_pushes.duration: 0.1, random_pushes.body: pelvis}
  # Plan latency: each plan held back this many 2 ms physics steps, and the planner compensating
  # (the lockstep emulator of real time; realtime Walk's latency p95 is about 11-13 ms, 6 steps).
  plan_delay:
    key: plan_delay_steps
    values: [4, 8, 11, 16]
    nominal: 0
    axes:
      base: [../scenarios/stand.yaml, ../scenarios/walk.yaml, ../scenarios/push.yaml]
