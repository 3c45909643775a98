#pragma once
// The seeded perturbation of one sampling candidate. Each (iteration, candidate) pair draws from
// its own stream, so a candidate's noise does not depend on which thread perturbs it, in which
// order, or how many candidates there are.

#include <mujoco/mujoco.h>

#include <cstdint>

namespace hbmpc::mpc_server::sampling {

// The random::DeriveSeed stream of candidate `candidate` (< 2³²) at planner iteration `iteration`.
inline uint64_t CandidateStream(uint64_t iteration, int candidate) {
  return (iteration << 32) | static_cast<uint32_t>(candidate);
}

// Per-actuator noise standard deviation. Relative (MJPC's convention): noise_std · ½(hi − lo) for
// ctrl-limited actuators and noise_std itself for the others (they have no range to scale by).
// Absolute: noise_std in ctrl units for every actuator. Writes m->nu entries.
void NoiseScales(const mjModel* m, double noise_std, bool absolute, double* scales);

// out = nominal + scales ⊙ N(0, 1) per knot and actuator (knot-major draws from Rng(seed)), clamped
// to ctrlrange for ctrl-limited actuators. nominal and out hold num_knots × nu entries.
void PerturbActions(const mjModel* m, const double* nominal, int num_knots, const double* scales,
                    uint64_t seed, double* out);

// Clamps num_knots × nu actions to ctrlrange for ctrl-limited actuators.
void ClampActions(const mjModel* m, int num_knots, double* actions);

}  // namespace hbmpc::mpc_server::sampling
