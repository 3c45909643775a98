#include "tests/costs/h1_scene.h"

#include <stdexcept>

namespace hbmpc::costs::testing {

H1Scene::H1Scene(const std::string& scene)
    : m(model::LoadModel(model::ResolveScene(scene))), d(model::MakeData(m.get())) {
  mj_resetDataKeyframe(m.get(), d.get(), model::RequireId(m.get(), mjOBJ_KEY, "home"));
  Forward();
}

ResidualInputs H1Scene::Inputs() const {
  return ResidualInputs{.sensordata = d->sensordata,
                        .qpos = d->qpos,
                        .qvel = d->qvel,
                        .act = d->act,
                        .ctrl = d->ctrl,
                        .time = d->time};
}

ResidualInputs H1Scene::SyntheticInputs() {
  if (sensordata_copy.empty()) {
    sensordata_copy.assign(d->sensordata, d->sensordata + m->nsensordata);
  }
  ResidualInputs in = Inputs();
  in.sensordata = sensordata_copy.data();
  return in;
}

double* H1Scene::SensorInCopy(const char* name) {
  if (sensordata_copy.empty()) SyntheticInputs();
  const int id = model::RequireId(m.get(), mjOBJ_SENSOR, name);
  return sensordata_copy.data() + m->sensor_adr[id];
}

std::vector<double> ResidualAt(const Cost& cost, const mjModel* m, const ResidualInputs& in) {
  std::vector<double> r(cost.residual_dim());
  cost.Residual(m, in, r.data());
  return r;
}

int TermOffset(const Cost& cost, const std::string& name) {
  int offset = 0;
  for (const CostTerm& term : cost.terms()) {
    if (term.name == name) return offset;
    offset += term.dim;
  }
  throw std::out_of_range("no cost term '" + name + "'");
}

}  // namespace hbmpc::costs::testing
