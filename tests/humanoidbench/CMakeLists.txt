# tests/humanoidbench
