# tests/costs
