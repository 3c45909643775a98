# Small enough for CI: every task and cost once, 1 s episodes of the scripted planner (a stand-in
# that exercises the processes, the bus and the report, not the MPC). A minute or so on 2 cores.
#
#   build/bin/hbmpc eval campaigns/smoke.yaml --out out/smoke
name: smoke
base: ../scenarios/stand.yaml
axes:
  task: [stand, walk, push]
  cost: [shaped, hb]
  seed: [0]
set:
  planner: scripted
  episode_seconds: 1
