#include "logger/recorder.h"

#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "bus/bus.h"
#include "bus/clock.h"
#include "bus/heartbeat.h"
#include "logger/message_types.h"

namespace hbmpc::logger {
namespace {

std::string Encode(const hbmpc_msgs::run_metadata_t& m) {
  std::string bytes(static_cast<size_t>(m.getEncodedSize()), '\0');
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

}  // namespace

nlohmann::json RecorderStats::ToJson() const {
  return {{"events_written", events_written},
          {"bytes_written", bytes_written},
          {"write_errors", write_errors},
          {"dropped", dropped},
          {"flushes", flushes},
          {"undecodable", undecodable},
          {"unknown", unknown},
          {"queue_high_water", queue_high_water},
          {"per_channel", per_channel},
          {"sequence_gaps", sequences.total_gaps()},
          {"streams", sequences.ToJson()}};
}

Recorder::Recorder(RecorderConfig config, hbmpc_msgs::run_metadata_t metadata)
    : config_(std::move(config)),
      lcm_(bus::WithLargeReceiveBuffer(config_.lcm_url)),
      publisher_(config_.lcm_url),
      queue_(config_.queue_capacity),
      metadata_(std::move(metadata)) {
  if (!lcm_.good()) throw std::runtime_error("cannot open the LCM bus " + config_.lcm_url);
  file_ = std::make_unique<lcm::LogFile>(config_.path, "w");
  if (!file_->good()) {
    throw std::runtime_error("cannot open " + config_.path +
                             " for writing: " + std::strerror(errno));
  }
  // seq 0 on its channel, like every first message of a publisher.
  metadata_.seq = 0;
  own_metadata_ = Encode(metadata_);
  RawEvent first;
  first.timestamp = metadata_.utime;  // taken before the bus opened: no event precedes it
  first.channel = config_.channels.run_metadata;
  first.data.assign(own_metadata_.begin(), own_metadata_.end());
  Write(std::move(first));
  fflush(file_->getFilePtr());
  last_flush_s_ = bus::MonotonicSeconds();
  lcm::Subscription* sub = lcm_.subscribe(".*", &Recorder::OnEvent, this);
  sub->setQueueCapacity(config_.subscription_capacity);
}

Recorder::~Recorder() {
  queue_.Close();
  if (writer_.joinable()) writer_.join();
}

void Recorder::OnEvent(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  RawEvent e;
  e.timestamp = rbuf->recv_utime;
  e.channel = channel;
  const auto* p = static_cast<const uint8_t*>(rbuf->data);
  e.data.assign(p, p + rbuf->data_size);
  received_.fetch_add(1, std::memory_order_relaxed);
  queue_.Push(std::move(e));
}

void Recorder::Write(RawEvent event) {
  const int len = static_cast<int>(event.data.size());
  const bool own_copy =
      event.channel == config_.channels.run_metadata && next_eventnum_ > 0 &&
      event.data.size() == own_metadata_.size() &&
      std::memcmp(event.data.data(), own_metadata_.data(), own_metadata_.size()) == 0;
  if (own_copy) return;
  // LCM stamps a fragmented message with its first fragment's arrival, so a small message that
  // completed meanwhile can carry a later stamp; the log keeps arrival order with ordered times.
  last_timestamp_ = std::max(last_timestamp_, event.timestamp);
  lcm::LogEvent le;
  le.eventnum = next_eventnum_;
  le.timestamp = last_timestamp_;
  le.channel = event.channel;
  le.datalen = len;
  le.data = event.data.data();
  const bool written = file_->writeEvent(&le) == 0;
  if (written) ++next_eventnum_;

  const MessageType type = IdentifyType(config_.channels, event.channel, event.data.data(), len);
  AnyMessage message;
  bool undecodable = false;
  if (type != MessageType::kUnknown) {
    wire::WireCheck why;
    message = DecodeAs(type, event.data.data(), len, &why);
    undecodable = std::holds_alternative<std::monostate>(message);
  }
  bool episode_ended = false;
  if (const auto* s = std::get_if<hbmpc_msgs::episode_status_t>(&message)) {
    episode_ended = s->phase == hbmpc_msgs::episode_status_t::PHASE_ENDED;
  }
  {
    std::lock_guard lock(stats_mutex_);
    if (!written) {
      ++stats_.write_errors;
    } else {
      ++stats_.events_written;
      stats_.bytes_written += len + static_cast<int64_t>(event.channel.size());
    }
    ++stats_.per_channel[event.channel];
    if (type == MessageType::kUnknown) ++stats_.unknown;
    if (undecodable) ++stats_.undecodable;
    if (type != MessageType::kUnknown && !undecodable) {
      const SequenceKey key = SequenceOf(event.channel, message);
      stats_.sequences.Add(key.stream, key.seq);
    }
  }
  if (episode_ended) {
    fflush(file_->getFilePtr());
    std::lock_guard lock(stats_mutex_);
    ++stats_.flushes;
  }
}

void Recorder::WriterLoop() {
  const auto wait = std::chrono::milliseconds(
      std::max<int64_t>(1, static_cast<int64_t>(config_.flush_interval_s * 1000 / 4)));
  while (true) {
    std::optional<RawEvent> e = queue_.Pop(wait);
    if (e) Write(std::move(*e));
    const double now = bus::MonotonicSeconds();
    if (now - last_flush_s_ >= config_.flush_interval_s) {
      fflush(file_->getFilePtr());
      last_flush_s_ = now;
      std::lock_guard lock(stats_mutex_);
      ++stats_.flushes;
    }
    if (!e && queue_.closed_and_empty()) break;
  }
  fflush(file_->getFilePtr());
}

void Recorder::Run(const std::function<bool()>& stop) {
  writer_ = std::thread([this] { WriterLoop(); });
  bus::Heartbeat heartbeat(&publisher_, config_.channels.heartbeat, "logger",
                           config_.heartbeat_period_s, 0);
  hbmpc_msgs::run_metadata_t published = metadata_;
  publisher_.Publish(config_.channels.run_metadata, &published);
  // Recording starts now: one state from the first heartbeat on (a READY beat followed at once by a
  // RUNNING one was a burst nobody needs).
  heartbeat.Publish(hbmpc_msgs::heartbeat_t::RUNNING, "recording " + config_.path);
  while (!stop()) {
    // Drain everything waiting before the next heartbeat check: handle() takes one message.
    if (lcm_.handleTimeout(50) > 0) {
      while (lcm_.handleTimeout(0) > 0) {
      }
    }
    heartbeat.Tick(hbmpc_msgs::heartbeat_t::RUNNING, "recording " + config_.path);
  }
  // Whatever LCM already holds was received before the stop: it belongs in the log.
  while (lcm_.handleTimeout(0) > 0) {
  }
  queue_.Close();
  writer_.join();
  file_.reset();  // closes the file
  std::lock_guard lock(stats_mutex_);
  stats_.dropped = queue_.dropped();
  stats_.queue_high_water = queue_.high_water();
}

RecorderStats Recorder::stats() const {
  std::lock_guard lock(stats_mutex_);
  RecorderStats s = stats_;
  s.dropped = queue_.dropped();
  s.queue_high_water = queue_.high_water();
  return s;
}

}  // namespace hbmpc::logger
