# Issue 19's "done when" table, the lockstep rows: the shipped scenarios (the planner plans on the
# shipped scene) against a plant that differs from it and against pushes, six seeds each. The
# unperturbed runs (20 s, 6 seeds per task) are the nominal baseline the targets compare with.
#
#   Walk, friction 0.5 and 0.4 ............... no fall on 6 of 6 (0.5: median >= 95 % of nominal)
#   Stand and Walk, 10 kg on the torso and every servo's gains -15 % .... >= 95 % of nominal, no fall
#   Stand, random horizontal pushes of 20 N s every 4-8 s for 60 s ....... no fall on 6 of 6
#   Walk, random pushes of 10 N s every 4-8 s for 60 s ................... no fall on 6 of 6
#   Push, box 0.6 kg (shipped 0.3) on a box friction of 0.5 ............. success on >= 5 of 6
#
# 60 runs; about 30 min on 2 idle cores with --jobs 2 (the 60 s runs take 1.5-2 min each):
#
#   build/bin/hbmpc eval campaigns/lab_targets.yaml --out out/lab_targets --jobs 2
name: lab_targets
axes:
  base: [../scenarios/stand.yaml, ../scenarios/walk.yaml, ../scenarios/push.yaml]
  seed: [0, 1, 2, 3, 4, 5]
sweeps:
  friction:
    key: plant.friction
    values: [0.5, 0.4]
    nominal: 1.0
    axes: {base: [../scenarios/walk.yaml]}
  load:
    key: plant.payload.mass
    values: [10]
    nominal: 0
    set: {plant.payload.body: torso_link, plant.servo_gain_scale.all: 0.85}
    axes: {base: [../scenarios/stand.yaml, ../scenarios/walk.yaml]}
  stand_push:
    key: random_pushes.impulse
    values: [20]
    nominal: 0
    set: {random_pushes.every: [4, 8], random_pushes.duration: 0.1, episode_seconds: 60}
    axes: {base: [../scenarios/stand.yaml]}
  walk_push:
    key: random_pushes.impulse
    values: [10]
    nominal: 0
    set: {random_pushes.every: [4, 8], random_pushes.duration: 0.1, episode_seconds: 60}
    axes: {base: [../scenarios/walk.yaml]}
  box:
    key: plant.push_box_mass
    values: [0.6]
    set: {plant.push_box_friction: 0.5}
    axes: {base: [../scenarios/push.yaml]}
