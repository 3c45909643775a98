#pragma once
// One process's connection to an LCM bus: typed subscriptions that check every message on the wire
// before decoding it (a hostile or corrupt message is counted and dropped, never trusted), per-
// channel sequence numbers on publish, and counters for what was received and rejected.
//
// LCM allows only one thread to call handle(); a Bus is used from one thread.

#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "bus/counters.h"
#include "bus/loss_counter.h"
#include "bus/rate_limited_log.h"
#include "wire/wire_check.h"

namespace hbmpc::bus {

// The kernel's default socket receive buffer (net.core.rmem_default, 208 KiB on Debian) holds
// ~10 ms of a sim publishing every step flat out, or three of iLQG's 60 KB plans: a process
// descheduled that long on a loaded machine lost messages the kernel dropped uncounted (the
// recorder lost states, the sim plans). A udpm URL that does not set recv_buf_size gets 8 MiB
// (the kernel caps it at net.core.rmem_max); other URLs are returned as they are.
std::string WithLargeReceiveBuffer(const std::string& url);

class Bus {
 public:
  // Throws std::runtime_error if the bus cannot be opened, saying what to check. Opens the URL
  // WithLargeReceiveBuffer; url() is the URL as given.
  explicit Bus(const std::string& url);

  const std::string& url() const { return url_; }

  // Whether one process publishes on the channel (states, plans), so that the holes in its
  // sequence numbers are messages lost on the way.
  enum class Publishers { kMany, kOne };

  // Calls handler for every message on channel that passes the wire check. Counters:
  // "<counter>_received" for each one handed on and "<counter>_undecodable" for each dropped; with
  // Publishers::kOne also "<counter>_lost", the messages that never arrived (LossCounter).
  // queue_capacity bounds how many undelivered messages LCM keeps for this subscription (older ones
  // beyond it are dropped by LCM, without a word: "_lost" is where they show).
  template <class T>
  void Subscribe(const std::string& channel, const std::string& counter,
                 std::function<void(const T&)> handler, int queue_capacity = 100,
                 Publishers publishers = Publishers::kMany);

  // Sets msg->seq to this channel's next sequence number and publishes.
  template <class T>
  void Publish(const std::string& channel, T* msg);

  // Publishes msg again with its seq unchanged (a repeat, not a new message).
  template <class T>
  void Resend(const std::string& channel, const T& msg) {
    EncodeAndPublish(channel, msg);
  }

  // Waits up to timeout_s for a message, then handles every message already waiting. Returns the
  // number handled (0 on timeout).
  int HandleFor(double timeout_s);
  // Handles every message already waiting, without blocking.
  int HandlePending() { return HandleFor(0.0); }

  Counters& counters() { return counters_; }
  const Counters& counters() const { return counters_; }

 private:
  struct RawHandler {
    std::function<void(const lcm::ReceiveBuffer*)> fn;
    void OnMessage(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) { fn(rbuf); }
  };
  bool WaitReadable(double timeout_s);
  // Encodes into encode_buffer_ and publishes: LCM's typed publish allocates a buffer per message,
  // and the realtime planner publishes after every iteration.
  template <class T>
  void EncodeAndPublish(const std::string& channel, const T& msg);

  std::string url_;
  lcm::LCM lcm_;
  Counters counters_;
  RateLimitedLog log_;
  std::vector<std::unique_ptr<RawHandler>> handlers_;
  std::unordered_map<std::string, int64_t> next_seq_;
  std::vector<uint8_t> encode_buffer_;
};

template <class T>
void Bus::Subscribe(const std::string& channel, const std::string& counter,
                    std::function<void(const T&)> handler, int queue_capacity,
                    Publishers publishers) {
  auto raw = std::make_unique<RawHandler>();
  const bool track = publishers == Publishers::kOne;
  if (track) counters_.Increment(counter + "_lost", 0);  // listed from the first heartbeat on
  raw->fn = [this, channel, counter, track, handler = std::move(handler),
             losses = LossCounter()](const lcm::ReceiveBuffer* rbuf) mutable {
    wire::WireCheck why;
    std::optional<T> msg =
        wire::DecodeChecked<T>(rbuf->data, static_cast<int>(rbuf->data_size), &why);
    if (!msg) {
      counters_.Increment(counter + "_undecodable");
      log_.Warn(channel, "dropped an undecodable message on " + channel + ": " + why.reason + " (" +
                             why.detail + ")");
      return;
    }
    counters_.Increment(counter + "_received");
    if (track) {
      const int64_t lost_before = losses.lost();
      losses.Observe(msg->seq);
      if (losses.lost() != lost_before) {
        counters_.Increment(counter + "_lost", losses.lost() - lost_before);
      }
    }
    handler(*msg);
  };
  lcm::Subscription* sub = lcm_.subscribe(channel, &RawHandler::OnMessage, raw.get());
  sub->setQueueCapacity(queue_capacity);
  handlers_.push_back(std::move(raw));
}

template <class T>
void Bus::Publish(const std::string& channel, T* msg) {
  msg->seq = next_seq_[channel]++;
  EncodeAndPublish(channel, *msg);
}

template <class T>
void Bus::EncodeAndPublish(const std::string& channel, const T& msg) {
  const int size = msg.getEncodedSize();
  if (static_cast<int>(encode_buffer_.size()) < size) encode_buffer_.resize(size);
  if (msg.encode(encode_buffer_.data(), 0, size) != size ||
      lcm_.publish(channel, encode_buffer_.data(), static_cast<unsigned int>(size)) != 0) {
    counters_.Increment("publish_failed");
  }
}

}  // namespace hbmpc::bus
