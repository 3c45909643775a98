#pragma once
// Tests that provoke diverging simulations on purpose: MuJoCo's warnings dropped for the scope
// instead of printed (and written to MUJOCO_LOG.TXT).

#include <mujoco/mujoco.h>

namespace hbmpc::testing {

class QuietWarnings {
 public:
  QuietWarnings() : previous_(mju_user_warning) {
    mju_user_warning = [](const char*) {};
  }
  ~QuietWarnings() { mju_user_warning = previous_; }
  QuietWarnings(const QuietWarnings&) = delete;
  QuietWarnings& operator=(const QuietWarnings&) = delete;

 private:
  void (*previous_)(const char*);
};

}  // namespace hbmpc::testing
