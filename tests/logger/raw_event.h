#pragma once
// A log event built in memory for the logger's unit tests: message m encoded on channel, with
// event number eventnum and a timestamp that rises with it.

#include <cstdint>
#include <string>

#include "logger/log_file.h"

namespace hbmpc::logger::testing {

template <class T>
RawEvent Event(const std::string& channel, const T& m, int64_t eventnum) {
  RawEvent e;
  e.eventnum = eventnum;
  e.timestamp = 1000 + eventnum;
  e.channel = channel;
  e.data.resize(static_cast<size_t>(m.getEncodedSize()));
  m.encode(e.data.data(), 0, static_cast<int>(e.data.size()));
  return e;
}

}  // namespace hbmpc::logger::testing
