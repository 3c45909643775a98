// The encoded sizes lcmtypes/README.md states, kept true: for every shipped scenario
// (scenarios/*.yaml) the test builds the real messages its processes publish — the state of its
// scene from the sim library after a reset, the plan of its planner with its settings after one
// iteration from that state, and (for a run with sensor_noise) the sensor message of the state —
// encodes them, and compares with the README's table row for that
// scenario. A scenario without a row, a row without a scenario, or a size that drifts fails, so
// the text cannot drift from the code. The byte counts are also worked out from the .lcm layouts.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "costs/task_cost.h"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "mpc_server/planner_factory.h"
#include "mpc_server/state_message.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan_message.h"
#include "scenario/scenario.h"
#include "sensors/sensors.h"
#include "sim_server/simulation.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = HBMPC_SOURCE_DIR;

// One row of the README's table:
//   | `stand.yaml` | state | plan | knots | feedback knots | gain knots | sensors |
struct Row {
  int state_bytes = 0, plan_bytes = 0, knots = 0, feedback_knots = 0, gain_knots = 0,
      sensors_bytes = 0;
};

std::map<std::string, Row> ReadmeTable() {
  std::ifstream in(kSource / "lcmtypes" / "README.md");
  std::map<std::string, Row> rows;
  std::string line;
  bool in_section = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Encoded sizes for the H1";
    if (!in_section || line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream cells_in(line.substr(1));
    for (std::string cell; std::getline(cells_in, cell, '|');) cells.push_back(cell);
    if (cells.size() < 7) continue;
    const std::string name =
        cells[0].substr(cells[0].find('`') + 1, cells[0].rfind('`') - cells[0].find('`') - 1);
    rows[name] = {std::stoi(cells[1]), std::stoi(cells[2]), std::stoi(cells[3]),
                  std::stoi(cells[4]), std::stoi(cells[5]), std::stoi(cells[6])};
  }
  return rows;
}

struct Messages {
  hbmpc_msgs::robot_state_t state;
  hbmpc_msgs::plan_t plan;
  hbmpc_msgs::robot_sensors_t sensors;
};

// What the scenario's sim and planner publish first, as they fill the messages.
Messages Publish(const scenario::Scenario& s) {
  Messages out;
  sim_server::Simulation sim(model::LoadModel(model::ResolveScene(s.scene)));
  sim_server::ResetRequest reset;
  reset.episode_id = 1;
  reset.seed = static_cast<uint64_t>(s.seed);
  reset.noise = s.reset_noise;
  sim.Reset(reset);
  sim.FillState(&out.state);
  sensors::SensorReader(sim.model()).Read(sim.data(), false, &out.sensors);

  const mjModel* m = sim.model();
  std::unique_ptr<mpc_server::Planner> planner =
      mpc_server::MakePlanner(s.planner, m, s.planner_settings);
  std::unique_ptr<costs::Cost> cost = costs::MakeTaskCost(m, s.task, s.cost);
  if (s.task == "push") cost->SetTarget(out.state.mocap_pos[0].data());
  planner->SetCost(cost.get());
  mpc_server::PlannerState state;
  mpc_server::FromStateMessage(out.state, &state);
  planner->SetState(state);
  mpc_server::ThreadPool pool(1);
  planner->Iterate(&pool);
  plan::Plan plan;
  planner->GetPlan(&plan);
  plan::ToMessage(plan, &out.plan);
  out.plan.planner = planner->name();
  return out;
}

std::vector<fs::path> ShippedScenarios() {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(kSource / "scenarios")) {
    if (entry.path().extension() == ".yaml") paths.push_back(entry.path());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(EncodedSizeTest, ReadmeStatesTheSizesOfEveryShippedScenariosMessages) {
  const std::map<std::string, Row> table = ReadmeTable();
  const std::vector<fs::path> scenarios = ShippedScenarios();
  ASSERT_GE(scenarios.size(), 10u);
  for (const fs::path& path : scenarios) {
    const std::string name = path.filename().string();
    SCOPED_TRACE(name);
    const scenario::Scenario s = scenario::LoadScenario(path.string());
    const Messages msg = Publish(s);
    const hbmpc_msgs::robot_state_t& st = msg.state;
    const hbmpc_msgs::plan_t& p = msg.plan;
    const hbmpc_msgs::robot_sensors_t& se = msg.sensors;
    // robot_state_t: hash 8, six int64 48, time 8, two booleans and an int8 3, applied_plan_seq 8,
    // source and trusted 2, the three base std triples 72, six int32 counts 24 (173 bytes), then 8
    // per double.
    EXPECT_EQ(st.getEncodedSize(),
              173 + 8 * (st.nq + st.nv + st.na + st.nu + 7 * st.nmocap + st.nsensordata));
    // plan_t: hash 8, five int64 40, the planner's name (4 + length + 1), an int8 1, eight int32
    // 32 (81 bytes + name), 8 per knot time and action, 8 (nq + nv + na) per feedback knot and
    // 4 nu ndx per gain knot.
    EXPECT_EQ(p.getEncodedSize(), 81 + 5 + static_cast<int>(p.planner.size()) +
                                      8 * p.num_knots * (1 + p.nu) +
                                      p.num_feedback_knots * 8 * (p.nq + p.nv + p.na) +
                                      p.num_gain_knots * 4 * p.nu * p.ndx);
    // robot_sensors_t: hash 8, seven int64 56, two booleans and an int8 3, gyro, accelerometer
    // and orientation 80, five int32 counts 20 (167 bytes), then 8 per double (two per joint,
    // ctrl, the objects' qpos and qvel, 7 per mocap body).
    EXPECT_EQ(se.getEncodedSize(), 167 + 8 * (2 * se.num_joints + se.nu + se.num_object_qpos +
                                              se.num_object_qvel + 7 * se.nmocap));
    const auto row = table.find(name);
    if (row == table.end()) {
      ADD_FAILURE() << "lcmtypes/README.md has no row | `" << name << "` | " << st.getEncodedSize()
                    << " | " << p.getEncodedSize() << " | " << p.num_knots << " | "
                    << p.num_feedback_knots << " | " << p.num_gain_knots << " | "
                    << se.getEncodedSize() << " |";
      continue;
    }
    EXPECT_EQ(row->second.state_bytes, st.getEncodedSize());
    EXPECT_EQ(row->second.plan_bytes, p.getEncodedSize());
    EXPECT_EQ(row->second.knots, p.num_knots);
    EXPECT_EQ(row->second.feedback_knots, p.num_feedback_knots);
    EXPECT_EQ(row->second.gain_knots, p.num_gain_knots);
    EXPECT_EQ(row->second.sensors_bytes, se.getEncodedSize());
    // One UDP datagram each: LCM 1.3.1 fragments larger messages, and one lost fragment loses it.
    EXPECT_LT(p.getEncodedSize(), 60000);
  }
  for (const auto& [name, row] : table) {
    EXPECT_TRUE(fs::exists(kSource / "scenarios" / name))
        << "lcmtypes/README.md has a row for " << name << ", which is not a shipped scenario";
  }
}

// The realtime scenarios publish a plan per iteration (30–140 a second): theirs stay small.
TEST(EncodedSizeTest, RealtimeStandAndWalkPlansFitIn16KB) {
  for (const char* name : {"stand_realtime.yaml", "walk_realtime.yaml"}) {
    SCOPED_TRACE(name);
    const scenario::Scenario s = scenario::LoadScenario((kSource / "scenarios" / name).string());
    EXPECT_LT(Publish(s).plan.getEncodedSize(), 16000);
  }
}

}  // namespace
}  // namespace hbmpc
