// `logger replay` of a real recording (sim_server on the realtime clock and the scripted planner,
// so the log spans seconds of wall time): a plain LCM subscriber receives every event of the log,
// byte for byte and in order on each channel, spread over the log's own time span divided by
// --speed.

#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <map>
#include <thread>
#include <vector>

#include "bus/clock.h"
#include "logger/log_file.h"
#include "tests/logger/recording_support.h"

namespace hbmpc::logger {
namespace {

using hbmpc::testing::BinPath;
using hbmpc::testing::Process;
using recording::ReadText;
using recording::RunToEnd;
using recording::TestDir;
using recording::WaitForLogger;
namespace fs = std::filesystem;

using Payloads = std::map<std::string, std::vector<std::vector<uint8_t>>>;

// Everything received, per channel, with LCM's receive times of the first and last event.
struct Receiver {
  Payloads payloads;
  int64_t first_utime = -1;
  int64_t last_utime = -1;
  void OnEvent(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    const auto* p = static_cast<const uint8_t*>(rbuf->data);
    payloads[channel].emplace_back(p, p + rbuf->data_size);
    if (first_utime < 0) first_utime = rbuf->recv_utime;
    last_utime = rbuf->recv_utime;
  }
};

// A realtime episode (2 s of sim time) recorded into `path`; false if any process failed.
bool RecordRealtimeEpisode(const fs::path& dir, const std::string& path, int port) {
  const std::string url = hbmpc::testing::TestBusUrl(port);
  Process recorder({BinPath("logger"), "--lcm-url", url, "record", path, "--run-id", "replay"},
                   (dir / "logger.log").string());
  if (!WaitForLogger(url)) return false;
  Process planner({BinPath("scripted_planner"), "--lcm-url", url, "--scene", "stand"},
                  (dir / "planner.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int sim =
      RunToEnd({BinPath("sim_server"), "--lcm-url", url, "--scene", "stand", "--clock", "realtime",
                "--publish-every", "5", "--autostart", "--max-sim-seconds", "2"},
               (dir / "sim.log").string());
  planner.Stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return sim == 0 && recorder.Stop(10) == 0;
}

TEST(Replay, DeliversEveryEventByteForByteAtTheLogsPaceScaledBySpeed) {
  const fs::path dir = TestDir("replay");
  const std::string path = (dir / "run.lcmlog").string();
  ASSERT_TRUE(RecordRealtimeEpisode(dir, path, 7821))
      << ReadText(dir / "logger.log") << ReadText(dir / "sim.log");
  LogFileVerdict verdict;
  const std::vector<RawEvent> events = ReadLogFile(path, &verdict);
  ASSERT_EQ(verdict.truncated_tail_bytes, 0);
  ASSERT_GT(events.size(), 300u);
  Payloads logged;
  for (const RawEvent& e : events) logged[e.channel].push_back(e.data);
  ASSERT_GT(logged["HBMPC_STATE"].size(), 150u);
  ASSERT_GT(logged["HBMPC_PLAN"].size(), 50u);
  const double log_span_s =
      1e-6 * static_cast<double>(events.back().timestamp - events.front().timestamp);
  // Long enough that playing at speed 1 instead of 4 could not pass the timing check below.
  ASSERT_GT(log_span_s, 1.5);

  const std::string url = hbmpc::testing::TestBusUrl(7822);
  // A large socket buffer: what is tested is the replay, not how fast this process reads.
  lcm::LCM lcm(url + "&recv_buf_size=8388608");
  ASSERT_TRUE(lcm.good());
  Receiver receiver;
  lcm.subscribe(".*", &Receiver::OnEvent, &receiver)->setQueueCapacity(1 << 16);
  // LCM's own traffic (its self-test on joining the group) is not the replay's.
  while (lcm.handleTimeout(100) > 0) {
  }
  receiver = Receiver{};

  const double speed = 4;
  Process replay({BinPath("logger"), "--lcm-url", url, "replay", path, "--speed", "4"},
                 (dir / "replay.log").string());
  auto all_received = [&] {
    for (const auto& [channel, payloads] : logged) {
      if (receiver.payloads[channel].size() < payloads.size()) return false;
    }
    return true;
  };
  const double deadline = bus::MonotonicSeconds() + log_span_s / speed + 20;
  while (!all_received() && bus::MonotonicSeconds() < deadline) lcm.handleTimeout(20);
  EXPECT_EQ(replay.Wait(10), 0) << ReadText(dir / "replay.log");
  while (lcm.handleTimeout(100) > 0) {
  }

  for (const auto& [channel, payloads] : logged) {
    const auto& got = receiver.payloads[channel];
    EXPECT_EQ(got.size(), payloads.size()) << channel;
    // Same bytes, same order.
    EXPECT_TRUE(got == payloads) << channel << ": the replayed payloads differ from the log's";
  }
  for (const auto& [channel, got] : receiver.payloads) {
    EXPECT_TRUE(logged.count(channel)) << "replay published " << got.size()
                                       << " events on a channel the log does not have: " << channel;
  }

  // The first event goes out at once and every later one at its log time / speed, never earlier;
  // the upper bound is loose (a noisy machine, scheduling of both processes).
  const double expected_s = log_span_s / speed;
  const double received_s = 1e-6 * static_cast<double>(receiver.last_utime - receiver.first_utime);
  RecordProperty("log_span_s", std::to_string(log_span_s));
  RecordProperty("received_span_s", std::to_string(received_s));
  EXPECT_GE(received_s, 0.95 * expected_s - 0.01) << "log span " << log_span_s << " s";
  EXPECT_LE(received_s, 1.25 * expected_s + 0.25) << "log span " << log_span_s << " s";
}

}  // namespace
}  // namespace hbmpc::logger
