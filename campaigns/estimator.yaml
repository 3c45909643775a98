# Issue 20's lockstep row: the shipped Stand, Walk and Push with the planner on state_estimator's
# estimate of the sim's noisy sensors (sensor_noise's defaults), six seeds; the score is the
# truth's. Compare with the same seeds on the true state (campaigns/lab_targets.yaml's
# unperturbed runs). 18 runs, about 20 min on 2 cores with --jobs 2:
#
#   build/bin/hbmpc eval campaigns/estimator.yaml --out out/estimator --jobs 2
name: estimator
axes:
  base: [../scenarios/stand.yaml, ../scenarios/walk.yaml, ../scenarios/push.yaml]
  state_source: [estimator]
  seed: [0, 1, 2, 3, 4, 5]
