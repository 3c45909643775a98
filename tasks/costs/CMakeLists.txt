# tasks/costs
