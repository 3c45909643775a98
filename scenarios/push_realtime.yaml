# h1-push planned in real time (issue 7): scenarios/push.yaml (its cost and sampling settings)
# with the sim paced to the wall clock and mpc_server iterating continuously on the freshest state
# (published every physics step), planning from it rolled forward by the measured delay.
# Lockstep gives predictive sampling 5 iterations per 20 ms; in real time one iteration of the
# lockstep settings took 22 ms, and the box was reached on 2 of 6 seeds. What makes it fit
# (docs/research/realtime.md, P19–P28):
# - end_link_contacts: the rollouts' model copy keeps only the feet and hands against the table,
#   the box and the floor — collision was a third of every step, most of it on pairs no task needs;
# - absolute_noise: every joint target gets the same 0.05 rad of noise instead of 5 % of half its
#   range, which gave a hip pitch 0.14 rad and a hip roll 0.02 — the lockstep emulator at the
#   realtime budget: 44 of 48 seeds against 30 of 48, falls 1 against 10;
# - planning_timestep 0.025 over the same 1 s horizon (41 steps) and 8 candidates (4 per thread):
#   9–10 ms iterations, so that with
# - fresh_state: each iteration starts on a state that arrived after the last plan, and the plan
#   is applied 10–12 ms after that state (p95 12–14 ms; 16–18 ms without).
# - weight.hb 0.01: the HumanoidBench reward's own term (1000 − reward, 0 in push.yaml's shaped
#   cost) at a hundredth, i.e. ≈ 10 while the box is farther than 5 cm from the target and 0
#   once it is within: the step that success is. Without it a third of the failures were the box
#   stopping 6–9 cm short with the robot up; in the emulator at this budget 47 of 48 seeds
#   against 42 of 48.
# Seeds 0–11 in real time: 82 of 84 runs succeed with all of it (two benchmark runs, five
# repetitions), 59 of 72 without weight.hb; lockstep (push.yaml): 11 of 12.
base: push.yaml
clock: realtime
cost_parameters:
  weight.hb: 0.01
fresh_state: on
planner_settings:
  planning_timestep: 0.025
  end_link_contacts: 1
  absolute_noise: 1
  num_candidates: 8
