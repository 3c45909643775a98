# tests/rollout
