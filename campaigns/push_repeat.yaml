# scenarios/push_repeat.yaml (60 s, targets re-spawn) over six seeds (issue 4: >= 6 targets
# reached, no fall). Heavy: about 15 minutes per run on 2 cores (20 sampling candidates).
#
#   build/bin/hbmpc eval campaigns/push_repeat.yaml --out out/push_repeat
name: push_repeat
base: ../scenarios/push_repeat.yaml
axes:
  seed: [0, 1, 2, 3, 4, 5]
