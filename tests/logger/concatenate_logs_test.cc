// Several files of one run (a logger restarted mid-run) read as one log by `logger report`: events
// in file order, only the first run_metadata_t kept, counts summed, sequence gaps counted across
// the boundary.

#include <gtest/gtest.h>

#include "logger/report.h"
#include "tests/logger/raw_event.h"

namespace hbmpc::logger {
namespace {

using testing::Event;

hbmpc_msgs::robot_state_t State(int64_t seq) {
  hbmpc_msgs::robot_state_t s{};
  s.seq = seq;
  s.episode_id = 1;
  s.physics_step = 10 * seq;
  return s;
}

hbmpc_msgs::run_metadata_t Metadata(const std::string& run_id) {
  hbmpc_msgs::run_metadata_t m{};
  m.run_id = run_id;
  return m;
}

// A file as a logger writes it: its metadata, then states first..last (seq), event numbers from 0.
DecodedLog File(const std::string& run_id, int64_t first, int64_t last, int64_t cut_tail = 0) {
  const bus::Channels channels;
  std::vector<RawEvent> raw = {Event(channels.run_metadata, Metadata(run_id), 0)};
  for (int64_t seq = first; seq <= last; ++seq) {
    raw.push_back(Event(channels.state, State(seq), static_cast<int64_t>(raw.size())));
  }
  DecodedLog log = DecodeEvents(std::move(raw), channels);
  log.file.truncated_tail_bytes = cut_tail;
  return log;
}

TEST(ConcatenateLogs, KeepsTheFirstMetadataAndCountsTheGapAcrossTheBoundary) {
  const DecodedLog all = ConcatenateLogs({File("first", 0, 4, 17), File("second", 8, 9)});
  ASSERT_EQ(all.events.size(), 1u + 5u + 2u);
  ASSERT_NE(all.metadata(), nullptr);
  EXPECT_EQ(all.metadata()->run_id, "first");
  const bus::Channels channels;
  EXPECT_EQ(all.per_channel.at(channels.run_metadata), 1);
  EXPECT_EQ(all.per_channel.at(channels.state), 7);
  const StreamCount& states = all.sequences.streams().at(channels.state);
  EXPECT_EQ(states.gaps, 3);  // 5, 6, 7 were published while no logger ran
  EXPECT_EQ(states.out_of_order, 0);
  EXPECT_EQ(all.sequences.total_gaps(), 3);
  EXPECT_EQ(all.file.truncated_tail_bytes, 17);
  // Event numbers restart in each file: that is not a loss on disk.
  EXPECT_EQ(all.eventnum_gaps, 0);
  // In order: the second file's states after the first's.
  const auto* last = std::get_if<hbmpc_msgs::robot_state_t>(&all.events.back().message);
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->seq, 9);
}

TEST(ConcatenateLogs, OneFileIsItselfAndNoneIsAnError) {
  const DecodedLog one = ConcatenateLogs({File("only", 0, 3)});
  EXPECT_EQ(one.events.size(), 5u);
  EXPECT_EQ(one.sequences.total_gaps(), 0);
  EXPECT_THROW(ConcatenateLogs({}), ReportError);
}

}  // namespace
}  // namespace hbmpc::logger
