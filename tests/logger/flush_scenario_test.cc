// Interval flushing: while the logger records (no stop signal yet), the log on disk already holds
// what it received up to about flush_interval_s ago, so a crash loses at most that much.
//
// The stream is a trickle of small numbered probes (10 Hz, ~110 bytes each on disk; ~1.4 kB/s
// with the logger's own heartbeats): a busy stream fills stdio's 4 KiB buffer within milliseconds
// and reaches the disk without any flush, which would hide a missing interval flush. Here the
// buffer takes seconds to fill, so only the flushes bound how stale the file is — which the
// control case shows by flushing rarely.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "bus/bus.h"
#include "bus/clock.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "logger/log_file.h"
#include "tests/logger/recording_support.h"

namespace hbmpc::logger {
namespace {

using hbmpc::testing::BinPath;
using hbmpc::testing::Process;
using recording::ReadText;
using recording::TestDir;
using recording::WaitForLogger;
namespace fs = std::filesystem;

constexpr char kProbeChannel[] = "FLUSH_PROBE";

struct Staleness {
  double worst_s = 0;  // age of the oldest probe not yet on disk, at the worst sample
  int64_t samples = 0;
  int64_t probes_sent = 0;
  int64_t probes_on_disk_at_end = -1;  // after the recorder stopped
  int recorder_status = -1;
};

int64_t ProbesOnDisk(const std::string& path) {
  LogFileVerdict verdict;  // a tail cut mid-event is expected while recording: not an error here
  const std::vector<RawEvent> events = ReadLogFile(path, &verdict);
  return std::count_if(events.begin(), events.end(),
                       [](const RawEvent& e) { return e.channel == kProbeChannel; });
}

// Records for `seconds` while publishing probes every 100 ms and, every 50 ms, reading the log
// as a crash would leave it: how long ago the oldest probe still missing from it was sent.
Staleness Measure(const std::string& name, int port, const std::vector<std::string>& flags,
                  double seconds) {
  const fs::path dir = TestDir(name);
  const std::string url = hbmpc::testing::TestBusUrl(port);
  const std::string path = (dir / "run.lcmlog").string();
  std::vector<std::string> argv = {BinPath("logger"), "--lcm-url", url, "record", path};
  argv.insert(argv.end(), flags.begin(), flags.end());
  Process recorder(argv, (dir / "logger.log").string());
  Staleness s;
  if (!WaitForLogger(url)) return s;
  bus::Bus bus(url);
  std::vector<double> sent_at;  // by probe number
  const double start = bus::MonotonicSeconds();
  double next_probe = start;
  while (bus::MonotonicSeconds() - start < seconds) {
    const double now = bus::MonotonicSeconds();
    if (now >= next_probe) {
      hbmpc_msgs::heartbeat_t probe{};
      probe.utime = bus::WallMicros();
      probe.process = "flush_probe";
      probe.pid = getpid();
      probe.period_s = 0.1;
      probe.state = hbmpc_msgs::heartbeat_t::RUNNING;
      bus.Publish(kProbeChannel, &probe);
      sent_at.push_back(bus::MonotonicSeconds());
      next_probe += 0.1;
    }
    const int64_t on_disk = ProbesOnDisk(path);
    const double sampled = bus::MonotonicSeconds();
    if (on_disk < static_cast<int64_t>(sent_at.size())) {
      s.worst_s = std::max(s.worst_s, sampled - sent_at[static_cast<size_t>(on_disk)]);
    }
    ++s.samples;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  s.probes_sent = static_cast<int64_t>(sent_at.size());
  s.recorder_status = recorder.Stop(10);
  s.probes_on_disk_at_end = ProbesOnDisk(path);
  return s;
}

TEST(IntervalFlush, TheFileOnDiskLagsTheBusByAtMostTheFlushInterval) {
  // The default interval (0.5 s); the recorder checks it every interval / 4 and reading the file
  // takes a little, hence the allowance.
  const Staleness s = Measure("flush_default", 7831, {}, 4.0);
  ASSERT_EQ(s.recorder_status, 0);
  EXPECT_GE(s.samples, 50);
  EXPECT_GE(s.probes_sent, 35);
  EXPECT_EQ(s.probes_on_disk_at_end, s.probes_sent);
  ::testing::Test::RecordProperty("worst_staleness_s", std::to_string(s.worst_s));
  EXPECT_LE(s.worst_s, 0.5 + 0.35);
}

// The control: the same trickle with flushes 10 s apart stays in memory for seconds, so the
// measurement above does see a file that lags.
TEST(IntervalFlush, ARareFlushLeavesSecondsOfEventsOnlyInMemory) {
  const Staleness s = Measure("flush_rare", 7832, {"--flush-interval", "10"}, 4.0);
  ASSERT_EQ(s.recorder_status, 0);
  EXPECT_EQ(s.probes_on_disk_at_end, s.probes_sent);  // SIGTERM still writes everything
  ::testing::Test::RecordProperty("worst_staleness_s", std::to_string(s.worst_s));
  EXPECT_GE(s.worst_s, 1.5);
}

}  // namespace
}  // namespace hbmpc::logger
