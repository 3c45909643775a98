#pragma once
// `logger record`: every channel of a bus into an LCM log (lcm::LogFile, so LCM's own tools read
// it). The run's metadata is the first event. LCM's handle() thread only copies events into a
// bounded queue; a writer thread writes, decodes (for the per-stream sequence counts), and flushes
// every flush_interval_s and whenever an episode ends. Stop() — SIGINT/SIGTERM in the process —
// handles what LCM has already received, drains the queue, flushes and closes.

#include <atomic>
#include <cstdint>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "bus/bus.h"
#include "bus/channels.h"
#include "hbmpc_msgs/run_metadata_t.hpp"
#include "logger/event_queue.h"
#include "logger/sequence_tracker.h"

namespace hbmpc::logger {

struct RecorderConfig {
  std::string path;
  std::string lcm_url;
  bus::Channels channels;
  double flush_interval_s = 0.5;
  size_t queue_capacity = 1 << 16;      // events between reception and disk
  int subscription_capacity = 1 << 16;  // events LCM keeps undelivered
  double heartbeat_period_s = 0.5;
};

struct RecorderStats {
  int64_t events_written = 0;
  int64_t bytes_written = 0;  // payload + channel bytes
  int64_t write_errors = 0;
  int64_t dropped = 0;  // queue full: never written
  int64_t flushes = 0;
  int64_t undecodable = 0;
  int64_t unknown = 0;
  size_t queue_high_water = 0;
  std::map<std::string, int64_t> per_channel;
  SequenceTracker sequences;
  nlohmann::json ToJson() const;
};

class Recorder {
 public:
  // Opens the log and writes `metadata` as its first event; throws std::runtime_error if the file
  // or the bus cannot be opened.
  Recorder(RecorderConfig config, hbmpc_msgs::run_metadata_t metadata);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Publishes the metadata on its channel and records until `stop` holds (checked every 50 ms).
  // Then handles what is already received, drains, flushes and closes.
  void Run(const std::function<bool()>& stop);
  RecorderStats stats() const;

 private:
  void OnEvent(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void WriterLoop();
  void Write(RawEvent event);

  RecorderConfig config_;
  std::unique_ptr<lcm::LogFile> file_;
  lcm::LCM lcm_;
  bus::Bus publisher_;  // heartbeats and the metadata, with sequence numbers
  EventQueue queue_;
  std::thread writer_;
  std::string own_metadata_;  // encoded: the copy that comes back from the bus is not logged twice
  int64_t next_eventnum_ = 0;
  int64_t last_timestamp_ = 0;
  double last_flush_s_ = 0;
  hbmpc_msgs::run_metadata_t metadata_;
  mutable std::mutex stats_mutex_;
  RecorderStats stats_;
  std::atomic<int64_t> received_{0};
};

}  // namespace hbmpc::logger
