#include "model/fingerprint.h"

#include <cstring>
#include <string_view>

namespace hbmpc::model {
namespace {

// FNV-1a over a canonical byte stream: stable across runs, processes and machines.
class Hasher {
 public:
  void Bytes(const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      hash_ ^= bytes[i];
      hash_ *= 0x100000001b3ull;
    }
  }
  void Int(int64_t value) { Bytes(&value, sizeof(value)); }
  // Rounded so that a value parsed from the same text on another machine hashes equally.
  void Real(double value) { Int(static_cast<int64_t>(value * 1e9 + (value < 0 ? -0.5 : 0.5))); }
  void Name(const mjModel* m, int adr) {
    const std::string_view name(m->names + adr);
    Int(static_cast<int64_t>(name.size()));
    Bytes(name.data(), name.size());
  }
  uint64_t value() const { return hash_; }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace

int64_t InterfaceFingerprint(const mjModel* m) {
  Hasher h;
  for (int size : {m->nq, m->nv, m->nu, m->na, m->nbody, m->njnt, m->nmocap, m->nsensor,
                   m->nsensordata, m->nkey}) {
    h.Int(size);
  }
  for (int i = 0; i < m->nbody; ++i) h.Name(m, m->name_bodyadr[i]);
  for (int i = 0; i < m->njnt; ++i) {
    h.Name(m, m->name_jntadr[i]);
    h.Int(m->jnt_type[i]);
    h.Int(m->jnt_qposadr[i]);
    h.Int(m->jnt_dofadr[i]);
    h.Int(m->jnt_bodyid[i]);
  }
  for (int i = 0; i < m->nu; ++i) {
    h.Name(m, m->name_actuatoradr[i]);
    h.Int(m->actuator_trntype[i]);
    h.Int(m->actuator_trnid[2 * i]);
    h.Int(m->actuator_ctrllimited[i]);
    h.Real(m->actuator_ctrlrange[2 * i]);
    h.Real(m->actuator_ctrlrange[2 * i + 1]);
  }
  for (int i = 0; i < m->nsensor; ++i) {
    h.Name(m, m->name_sensoradr[i]);
    h.Int(m->sensor_type[i]);
    h.Int(m->sensor_objtype[i]);
    h.Int(m->sensor_objid[i]);
    h.Int(m->sensor_dim[i]);
    h.Int(m->sensor_adr[i]);
  }
  for (int i = 0; i < m->nkey; ++i) h.Name(m, m->name_keyadr[i]);
  int64_t fingerprint;
  const uint64_t value = h.value();
  std::memcpy(&fingerprint, &value, sizeof(fingerprint));
  return fingerprint;
}

}  // namespace hbmpc::model
