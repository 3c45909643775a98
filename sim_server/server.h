#pragma once
// sim_server's loop on the bus: episode commands in, plans in, states and heartbeats out, under one
// of three clocks.
//   lockstep — every plan_every physics steps publish the state (awaiting_plan) and wait for the
//              plan that answers it: deterministic, as fast as the planner allows;
//   realtime — paced to the wall clock; plans are adopted whenever they arrive;
//   free     — as fast as possible, adopting plans whenever they arrive (benchmarks).

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/channels.h"
#include "bus/heartbeat.h"
#include "disturbances/schedule.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_sensors_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "sensors/noise.h"
#include "sensors/sensors.h"
#include "sim_server/latency_histogram.h"
#include "sim_server/simulation.h"

namespace hbmpc::sim_server {

enum class Clock { kLockstep, kRealtime, kFree };
// "lockstep" | "realtime" | "free"; throws std::invalid_argument naming the allowed values.
Clock ParseClock(const std::string& name);
const char* ClockName(Clock clock);

struct ServerConfig {
  Clock clock = Clock::kLockstep;
  int plan_every = 10;         // lockstep: physics steps between planning boundaries
  int publish_every = 1;       // physics steps between published states (boundaries always publish)
  double realtime_rate = 1.0;  // realtime: sim seconds per wall second
  double heartbeat_period_s = 0.5;
  double plan_timeout_s = 0;  // lockstep: step on the fallback after this long (0: wait forever)
  // Lockstep: hold each plan back this many physics steps after the state it answers, the old plan
  // running meanwhile — a realtime planner's latency, reproduced deterministically so that its
  // effect can be studied seed by seed (docs/research/realtime.md). 0: adopt plans at once.
  int plan_delay_steps = 0;
  // Lockstep: also wait, at each boundary, for the task manager's episode status acknowledging the
  // boundary state — so that its commands (a re-spawned target, STOP) land at a deterministic step.
  bool wait_for_episode_status = false;
  std::optional<ResetRequest> autostart;  // reset and start without an episode command
  double max_sim_seconds = 0;             // exit after this much sim time (0: run until stopped)
  // A step under a plan answering a state older than this (sim s) counts as a stale-plan step:
  // one planning step of the planners' default 0.015 s timestep.
  double stale_plan_age_s = 0.015;
  // Publish one robot_sensors_t per physics step on the sensors channel, with this noise (the
  // noise's draws are seeded by each reset's seed). Off: nothing of it runs.
  bool publish_sensors = false;
  sensors::NoiseSpec sensor_noise;
};

// What the run did, printed as JSON when sim_server exits.
struct ServerSummary {
  int64_t physics_steps = 0;
  double sim_seconds = 0;
  double wall_seconds = 0;  // while running (between START and the end)
  double realtime_factor = 0;
  double steps_per_second = 0;
  double lockstep_wait_seconds = 0;
  int64_t plan_steps = 0;
  int64_t fallback_steps = 0;
  LatencyHistogram plan_latencies_ms;  // state published → first step under the answering plan
  int64_t stale_plan_steps = 0;        // plan steps whose plan is older than stale_plan_age_s
  double plan_age_sum_s = 0;           // over plan_steps: sim time since the answered state
  double plan_age_max_s = 0;
  int64_t past_feedback_steps = 0;  // plan steps past the plan's feedback knots (feed-forward)
  bool diverged = false;
  std::string divergence_reason;
  // With --plant / --plant-randomization: the plant of the last reset (every value drawn), the
  // ranges, and the episode and seed it was drawn for. Absent from the JSON without them.
  bool has_plant = false;
  bool plant_drawn = false;  // a reset has drawn it (before one, the model is the shipped scene)
  plant::PlantSpec plant;
  plant::PlantRandomization plant_randomization;
  int64_t plant_episode_id = -1;
  uint64_t plant_seed = 0;
  // With --disturbances: the spec, and every disturbance applied (each as it started, with its
  // episode), the first kMaxListedDisturbances of them listed. Absent from the JSON without it.
  bool has_disturbances = false;
  disturbances::DisturbanceSpec disturbance_spec;
  struct AppliedDisturbance {
    int64_t episode_id = 0;
    disturbances::Disturbance disturbance;
  };
  std::vector<AppliedDisturbance> disturbances_applied;
  int64_t disturbances_applied_count = 0;
  static constexpr size_t kMaxListedDisturbances = 10000;
  // With --publish-sensors: the noise, the sensor messages published and those the noise model
  // dropped, and the sim thread's CPU time spent reading, corrupting and publishing them. Absent
  // without it.
  bool has_sensors = false;
  sensors::NoiseSpec sensor_noise;
  int64_t sensors_published = 0;
  int64_t sensors_dropped = 0;
  double sensors_seconds = 0;
};

class SimServer {
 public:
  SimServer(ServerConfig config, bus::Channels channels, bus::Bus* bus, Simulation* sim);

  // Runs until SIGINT/SIGTERM or max_sim_seconds (or, with max_sim_seconds, a divergence). Returns
  // the process exit code: 1 when a bounded run diverged, else 0.
  int Run();
  ServerSummary Summary() const;

 private:
  void OnPlan(const hbmpc_msgs::plan_t& msg);
  void OnCommand(const hbmpc_msgs::episode_command_t& msg);
  void OnEpisodeStatus(const hbmpc_msgs::episode_status_t& msg);
  bool BoundaryReleased() const;
  void DoReset(const ResetRequest& request);
  void AdoptDelayedPlans();
  void StepOnce();
  // One disturbance_t per disturbance the last step started, and the summary's list.
  void AnnounceDisturbances();
  void RunLockstep();
  void RunPaced(bool realtime);
  // Publishes the current state; returns the message sent. With sensors, also the sensor message
  // of the same physics step, naming that state.
  const hbmpc_msgs::robot_state_t& PublishState(bool awaiting_plan);
  // Reads the sensors of the current state (after a step, or after a reset when !stepped) into
  // sensors_msg_, with this reading's noise; it is published with the next state of the same
  // physics step, or by FlushSensors.
  void ReadSensors(bool stepped);
  // Publishes the last reading unless it was already (states of the same step publish it again).
  // In lockstep a boundary's reading waits for its awaiting state.
  void FlushSensors();
  void PublishSensors(int64_t state_seq, bool awaiting_plan);
  void Beat();
  bool Finished() const;

  ServerConfig config_;
  bus::Channels channels_;
  bus::Bus* bus_;
  Simulation* sim_;
  bus::Heartbeat heartbeat_;
  bus::RateLimitedLog log_;

  bool running_ = false;
  // Lockstep boundary bookkeeping.
  int64_t awaited_state_seq_ = -1;
  hbmpc_msgs::robot_state_t last_state_{};
  bool boundary_answered_ = false;
  bool boundary_acknowledged_ = false;
  // Plans held back by plan_delay_steps, each with the physics step it takes over at.
  std::deque<std::pair<int64_t, ValidatedPlan>> delayed_plans_;
  // Latency: wall time each state was published, by state seq (ring of recent ones).
  std::vector<std::pair<int64_t, double>> published_at_;
  int64_t last_applied_plan_ = -1;

  int64_t last_state_seq_ = -1;
  // Sensors (config_.publish_sensors): the reader and noise of the sim's model, the current
  // step's reading, whether it has gone out yet, and whether the last message sent is the one to
  // resend with a resent state.
  std::optional<sensors::SensorReader> sensor_reader_;
  std::optional<sensors::NoiseModel> sensor_noise_;
  hbmpc_msgs::robot_sensors_t sensors_msg_{};
  bool sensors_pending_ = false;
  bool sensors_resendable_ = false;
  double run_started_s_ = 0;
  bool plant_drawn_ = false;
  int64_t plant_episode_id_ = -1;
  uint64_t plant_seed_ = 0;
  ServerSummary summary_;
};

}  // namespace hbmpc::sim_server
