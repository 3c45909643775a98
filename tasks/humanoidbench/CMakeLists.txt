# tasks/humanoidbench
