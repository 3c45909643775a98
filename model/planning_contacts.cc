#include "model/planning_contacts.h"

#include <stdexcept>
#include <vector>

namespace hbmpc::model {
namespace {

constexpr int kStaticBit = 1;
constexpr int kObjectBit = 2;

}  // namespace

PlanningContactCounts KeepEndLinkContacts(mjModel* m) {
  std::vector<int> children(m->nbody, 0);
  std::vector<int> tree_size(m->nbody, 0);  // bodies per tree, indexed by root
  for (int b = 1; b < m->nbody; ++b) {
    ++children[m->body_parentid[b]];
    ++tree_size[m->body_rootid[b]];
  }
  PlanningContactCounts counts;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;
    const int body = m->geom_bodyid[g];
    int contype = 0;
    int conaffinity = 0;
    if (m->body_weldid[body] == 0) {  // the static world
      contype = kStaticBit;
      conaffinity = kObjectBit;
    } else if (tree_size[m->body_rootid[body]] == 1) {  // a free object
      contype = kObjectBit;
      conaffinity = kStaticBit | kObjectBit;
    } else if (children[body] == 0) {  // an end link: foot or hand
      conaffinity = kStaticBit | kObjectBit;
      ++counts.end_link_geoms;
    } else {
      ++counts.silenced_geoms;
    }
    m->geom_contype[g] = contype;
    m->geom_conaffinity[g] = conaffinity;
  }
  return counts;
}

ModelPtr PlanningCopy(const mjModel* model, double timestep, bool end_link_contacts) {
  ModelPtr copy(mj_copyModel(nullptr, model));
  if (!copy) throw std::runtime_error("mj_copyModel failed for the planning model");
  copy->opt.timestep = timestep;
  if (end_link_contacts) KeepEndLinkContacts(copy.get());
  return copy;
}

}  // namespace hbmpc::model
