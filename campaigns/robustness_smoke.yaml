# A tiny campaigns/robustness.yaml for the test suite (eval_test): the shipped lockstep Stand
# (iLQG) for 1 s, seed 0, unperturbed and with the floor's friction at 0.5, 10 kg on the torso,
# plans held back 8 physics steps and a 40 N·s push at 0.5 s: 5 runs of a few seconds each, and a
# Robustness section.
#
#   build/bin/hbmpc eval campaigns/robustness_smoke.yaml --out out/robustness_smoke
name: robustness_smoke
axes:
  base: [../scenarios/stand.yaml]
  seed: [0]
set:
  episode_seconds: 1
sweeps:
  friction: {key: plant.friction, values: [0.5], nominal: 1.0}
  payload: {key: plant.payload.mass, values: [10], nominal: 0, set: {plant.payload.body: torso_link}}
  plan_delay: {key: plan_delay_steps, values: [8], nominal: 0}
  push: {key: random_pushes.impulse, values: [40], nominal: 0, set: {random_pushes.every: [0.5, 0.5], random_pushes.duration: 0.1}}
