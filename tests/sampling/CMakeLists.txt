# tests/sampling
