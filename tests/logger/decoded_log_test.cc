// Decoding by channel and by fingerprint, sequence-gap counting, the check's verdict, and the CSV
// export's exact round trip.

#include "logger/decoded_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "logger/check.h"
#include "logger/export_csv.h"
#include "tests/logger/raw_event.h"

namespace hbmpc::logger {
namespace {

using testing::Event;

hbmpc_msgs::robot_state_t State(int64_t seq) {
  hbmpc_msgs::robot_state_t s{};
  s.seq = seq;
  s.episode_id = 1;
  s.physics_step = 10 * seq;
  s.time = 0.02 * static_cast<double>(seq);
  s.nq = 3;
  // Values whose shortest decimal forms need all 17 digits, plus signed zero and extremes.
  s.qpos = {0.1 + 0.2, -0.0, std::nextafter(1.0, 2.0)};
  s.nv = 2;
  s.qvel = {std::numeric_limits<double>::denorm_min(), -1.7976931348623157e308};
  s.nu = 1;
  s.ctrl = {M_PI * static_cast<double>(seq)};
  s.nmocap = 1;
  s.mocap_pos = {{1.0 / 3.0, 2.0, 3.0}};
  s.mocap_quat = {{1, 0, 0, 0}};
  s.nsensordata = 2;
  s.sensordata = {std::exp(1.0), 1e-300};
  return s;
}

TEST(SequenceTracker, CountsGapsRepeatsAndReordering) {
  SequenceTracker t;
  for (int64_t seq : {3, 4, 4, 7, 5, 8}) t.Add("S", seq);
  const StreamCount& s = t.streams().at("S");
  EXPECT_EQ(s.received, 6);
  EXPECT_EQ(s.missed_at_start, 3);  // 0, 1, 2 were never seen
  EXPECT_EQ(s.repeats, 1);          // the second 4
  EXPECT_EQ(s.gaps, 2);             // 5 and 6 skipped between 4 and 7 (5 came late)
  EXPECT_EQ(s.out_of_order, 1);     // 5 after 7
  EXPECT_EQ(s.last_seq, 8);
  EXPECT_EQ(t.total_gaps(), 2);
}

// A publisher started again numbers from 0 (or far below its last number): a restart, not
// disorder, and its numbers are followed afresh.
TEST(SequenceTracker, APublisherNumberingAgainIsARestart) {
  SequenceTracker t;
  for (int64_t seq : {0, 1, 2, 0, 1, 3, 200, 100, 101}) t.Add("S", seq);
  const StreamCount& s = t.streams().at("S");
  EXPECT_EQ(s.restarts, 2);  // 0 after 2, 100 after 200
  EXPECT_EQ(s.out_of_order, 0);
  EXPECT_EQ(s.gaps, 1 + 196);  // 2 after 1 and 3; 4 .. 199 before 200
  EXPECT_EQ(s.last_seq, 101);
}

TEST(DecodedLog, IdentifiesByChannelThenFingerprintAndCountsGapsPerPublisher) {
  std::vector<RawEvent> raw;
  raw.push_back(Event("HBMPC_STATE", State(0), 0));
  raw.push_back(Event("HBMPC_STATE", State(2), 1));   // state 1 lost on the bus
  raw.push_back(Event("OTHER_STATES", State(0), 2));  // found by fingerprint
  hbmpc_msgs::heartbeat_t a{}, b{};
  a.process = "a";
  b.process = "b";
  a.seq = 0;
  b.seq = 0;
  raw.push_back(Event("HBMPC_HEARTBEAT", a, 3));
  raw.push_back(Event("HBMPC_HEARTBEAT", b, 4));  // another publisher: not a repeat of a's 0
  a.seq = 1;
  raw.push_back(Event("HBMPC_HEARTBEAT", a, 5));
  RawEvent foreign;
  foreign.eventnum = 6;
  foreign.timestamp = 2000;
  foreign.channel = "LCM_SELF_TEST";
  foreign.data = {'l', 'c', 'm'};
  raw.push_back(foreign);
  RawEvent broken = Event("HBMPC_STATE", State(3), 7);
  broken.data.resize(broken.data.size() - 4);  // the last sensordata double cut short
  raw.push_back(broken);

  const DecodedLog log = DecodeEvents(raw, bus::Channels{});
  ASSERT_EQ(log.events.size(), 8u);
  EXPECT_EQ(log.events[2].type, MessageType::kRobotState);
  EXPECT_TRUE(std::holds_alternative<hbmpc_msgs::robot_state_t>(log.events[2].message));
  EXPECT_EQ(log.unknown_count(), 1);
  EXPECT_EQ(log.undecodable_count(), 1);
  EXPECT_EQ(log.undecodable.at("HBMPC_STATE").count, 1);
  EXPECT_EQ(log.decoded_count(), 6);
  EXPECT_EQ(log.sequences.streams().at("HBMPC_STATE").gaps, 1);
  EXPECT_EQ(log.sequences.streams().at("HBMPC_HEARTBEAT/a").received, 2);
  EXPECT_EQ(log.sequences.streams().at("HBMPC_HEARTBEAT/b").repeats, 0);
  EXPECT_EQ(log.sequences.total_gaps(), 1);

  const CheckResult r = CheckLog(log, "test.lcmlog");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.verdict.find("undecodable: 1"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("1 sequence numbers missing"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("skipped 1 events of unknown types"), std::string::npos) << r.verdict;
}

// Sensor messages are the logger's too: by their channel, and by fingerprint on another one; the
// CSV export has their readings.
TEST(DecodedLog, SensorMessagesAreDecodedAndExported) {
  hbmpc_msgs::robot_sensors_t s{};
  s.seq = 3;
  s.physics_step = 12;
  s.num_joints = 2;
  s.joint_pos = {0.25, -0.5};
  s.joint_vel = {1, 2};
  s.accelerometer[2] = 9.81;
  s.orientation[0] = 1;
  s.noise = hbmpc_msgs::robot_sensors_t::NOISE_MODEL;
  std::vector<RawEvent> raw = {Event("HBMPC_SENSORS", s, 0), Event("ELSEWHERE", s, 1)};
  const DecodedLog log = DecodeEvents(raw, bus::Channels{});
  ASSERT_EQ(log.events.size(), 2u);
  for (const DecodedEvent& e : log.events) {
    EXPECT_EQ(e.type, MessageType::kRobotSensors) << e.channel;
    ASSERT_TRUE(std::holds_alternative<hbmpc_msgs::robot_sensors_t>(e.message));
    EXPECT_EQ(std::get<hbmpc_msgs::robot_sensors_t>(e.message).joint_pos, s.joint_pos);
  }
  EXPECT_EQ(MessageTypeName(MessageType::kRobotSensors), "robot_sensors_t");
  EXPECT_EQ(log.sequences.streams().at("HBMPC_SENSORS").received, 1);
  std::stringstream csv;
  ExportTables(log).at("HBMPC_SENSORS").Write(csv);
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  const std::vector<std::string> columns = SplitCsvLine(header), cells = SplitCsvLine(row);
  const auto at = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    EXPECT_NE(it, columns.end()) << name;
    return cells.at(static_cast<size_t>(it - columns.begin()));
  };
  EXPECT_EQ(at("physics_step"), "12");
  EXPECT_EQ(std::strtod(at("joint_pos_1").c_str(), nullptr), -0.5);
  EXPECT_EQ(std::strtod(at("accelerometer_2").c_str(), nullptr), 9.81);
  EXPECT_EQ(at("noise"), "1");
}

TEST(ExportCsv, StateValuesRoundTripExactly) {
  std::vector<RawEvent> raw = {Event("HBMPC_STATE", State(1), 0),
                               Event("HBMPC_STATE", State(2), 1)};
  const DecodedLog log = DecodeEvents(raw, bus::Channels{});
  const auto tables = ExportTables(log);
  ASSERT_EQ(tables.count("HBMPC_STATE"), 1u);
  std::stringstream csv;
  tables.at("HBMPC_STATE").Write(csv);
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  for (int64_t seq : {1, 2}) {
    ASSERT_TRUE(std::getline(csv, line));
    const std::vector<std::string> cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), header.size());
    const hbmpc_msgs::robot_state_t s = State(seq);
    auto value = [&](const std::string& column) {
      const auto it = std::find(header.begin(), header.end(), column);
      EXPECT_NE(it, header.end()) << column;
      return std::strtod(cells[static_cast<size_t>(it - header.begin())].c_str(), nullptr);
    };
    auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
    for (size_t i = 0; i < s.qpos.size(); ++i) {
      EXPECT_TRUE(same_bits(value("qpos_" + std::to_string(i)), s.qpos[i])) << i;
    }
    for (size_t i = 0; i < s.qvel.size(); ++i) {
      EXPECT_TRUE(same_bits(value("qvel_" + std::to_string(i)), s.qvel[i])) << i;
    }
    EXPECT_TRUE(same_bits(value("ctrl_0"), s.ctrl[0]));
    EXPECT_TRUE(same_bits(value("mocap_pos_0_0"), s.mocap_pos[0][0]));
    EXPECT_TRUE(same_bits(value("sensordata_1"), s.sensordata[1]));
    EXPECT_TRUE(same_bits(value("time"), s.time));
    EXPECT_EQ(value("log_timestamp"), 1000 + seq - 1);
  }
}

TEST(CsvTable, QuotesCellsWithCommasAndQuotes) {
  CsvTable t;
  CsvTable::Row r;
  r.Set("detail", std::string("a, \"b\""));
  t.Add(r);
  std::stringstream out;
  t.Write(out);
  std::string header, line;
  std::getline(out, header);
  std::getline(out, line);
  EXPECT_EQ(line, "\"a, \"\"b\"\"\"");
  EXPECT_EQ(SplitCsvLine(line), std::vector<std::string>{"a, \"b\""});
}

}  // namespace
}  // namespace hbmpc::logger
