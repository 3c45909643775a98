#include "model/reset.h"

#include "model/model.h"
#include "random/rng.h"

namespace hbmpc::model {

void ResetToKeyframe(const mjModel* m, mjData* d, const std::string& keyframe, uint64_t seed,
                     double noise) {
  const int key = RequireId(m, mjOBJ_KEY, keyframe);
  mj_resetDataKeyframe(m, d, key);
  random::Rng rng(seed);
  for (int i = 0; i < m->nq; ++i) d->qpos[i] += rng.Uniform(-noise, noise);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0;
  mj_forward(m, d);
}

}  // namespace hbmpc::model
