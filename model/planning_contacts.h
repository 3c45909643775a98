#pragma once
// A cheaper planning model: only the contacts the tasks are made of. Collision detection is a
// third of an H1 step on the Push scene (callgrind, docs/research/realtime.md P11), most of it
// spent on geom pairs whose contacts no task needs — the robot against itself, its thighs and
// torso against the table. The physics keeps the full model; only a planner's copy is changed.

#include <mujoco/mujoco.h>

#include "model/model.h"

namespace hbmpc::model {

struct PlanningContactCounts {
  int end_link_geoms = 0;  // robot geoms that still collide (with the world and free objects)
  int silenced_geoms = 0;  // robot geoms that no longer collide with anything
};

// Rewrites contype/conaffinity of every colliding geom so that MuJoCo's filter keeps exactly:
//  - an articulated body's end links (bodies without children: the H1's feet and hands) against
//    the static world (bodies welded to the world: floor, table) and free objects (the box);
//  - free objects against the static world and each other.
// Every other robot geom (and every robot–robot pair) is removed from collision. "Articulated"
// means a tree of more than one body under the world; a single free body is an object.
// Geoms that did not collide keep contype = conaffinity = 0; explicit <pair>s are untouched.
PlanningContactCounts KeepEndLinkContacts(mjModel* m);

// A planner's copy of the sim's model: stepping with `timestep`, and with end_link_contacts only
// the contacts KeepEndLinkContacts keeps. Throws std::runtime_error if MuJoCo cannot copy it.
ModelPtr PlanningCopy(const mjModel* model, double timestep, bool end_link_contacts);

}  // namespace hbmpc::model
