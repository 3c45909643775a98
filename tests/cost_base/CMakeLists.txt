# tests/cost_base
