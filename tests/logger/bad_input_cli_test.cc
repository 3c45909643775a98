// The `logger` executable itself on files that are no usable log: every reading subcommand (report,
// export, check, replay, resim) on an empty file, random bytes, a log cut off mid-event, a log of
// another project's types and a missing file exits with status 1 — not a signal, not an uncaught
// exception — and says what is wrong. The library's verdicts on the same files are tested in
// log_file_test; this is what a user sees. A scenario test (private bus), because a replay or resim
// that failed to refuse would publish.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "bus/channels.h"
#include "logger/run_metadata.h"
#include "tests/logger/raw_event.h"
#include "tests/logger/recording_support.h"

namespace hbmpc::logger {
namespace {

namespace fs = std::filesystem;
using hbmpc::testing::BinPath;
using recording::ReadText;
using recording::RunToEnd;
using recording::TestDir;

struct BadFile {
  std::string name;
  std::string problem;  // what every subcommand's message must say
};

class LoggerCommandLine : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(TestDir("bad_input"));
    testing::WriteBytes(Path("empty"), {});
    testing::WriteBytes(Path("random"), testing::RandomBytes(100000, 11));
    // A log `logger record` could have written (its metadata first, then heartbeats), cut 5 bytes
    // into its last event: only its truncation is wrong with it.
    const bus::Channels channels;
    std::vector<RawEvent> events = {testing::Event(
        channels.run_metadata, MakeRunMetadata({.run_id = "cut", .git_commit = "abc"}, 1000), 0)};
    for (int i = 1; i <= 3; ++i) {
      hbmpc_msgs::heartbeat_t hb{};
      hb.seq = i - 1;
      hb.process = "sim_server";
      events.push_back(testing::Event(channels.heartbeat, hb, i));
    }
    testing::WriteLcmLog(Path("whole"), events);
    testing::WriteTruncatedCopy(Path("whole"), Path("truncated"), 5);
    testing::WriteLcmLog(Path("foreign"), testing::ForeignEvents(4));
  }
  static void TearDownTestSuite() { delete dir_; }

  static std::string Path(const std::string& name) { return (*dir_ / (name + ".lcmlog")).string(); }

  // Runs every reading subcommand on the file and checks the exit and the message.
  static void ExpectEverySubcommandRefuses(const BadFile& file) {
    const std::string log = Path(file.name);
    const std::string url = hbmpc::testing::TestBusUrl(7841);
    const std::vector<std::vector<std::string>> commands = {
        {"report", log},
        {"export", log, "--out", (*dir_ / ("csv_" + file.name)).string()},
        {"check", log},
        {"replay", log, "--speed", "0"},
        {"resim", log, "--timeout", "20"}};
    for (const auto& command : commands) {
      SCOPED_TRACE(file.name + ": logger " + command.front());
      std::vector<std::string> argv = {BinPath("logger"), "--lcm-url", url};
      argv.insert(argv.end(), command.begin(), command.end());
      const std::string out = (*dir_ / (file.name + "_" + command.front() + ".log")).string();
      // 1: refused. A crash would be 128 + its signal (134 for an uncaught exception's abort).
      EXPECT_EQ(RunToEnd(argv, out, 60), 1) << ReadText(out);
      EXPECT_NE(ReadText(out).find(file.problem), std::string::npos) << ReadText(out);
    }
    EXPECT_FALSE(fs::exists(*dir_ / ("csv_" + file.name))) << "export wrote from a refused log";
  }

  static fs::path* dir_;
};
fs::path* LoggerCommandLine::dir_ = nullptr;

TEST_F(LoggerCommandLine, RefusesAnEmptyFile) {
  ExpectEverySubcommandRefuses({"empty", "is empty"});
}

TEST_F(LoggerCommandLine, RefusesRandomBytes) {
  ExpectEverySubcommandRefuses({"random", "is not an LCM log"});
}

TEST_F(LoggerCommandLine, RefusesATruncatedLog) {
  ExpectEverySubcommandRefuses({"truncated", "truncated"});
  // The untruncated file passes the same gate: the cut is what was refused.
  const std::string out = (*dir_ / "whole_check.log").string();
  EXPECT_EQ(RunToEnd({BinPath("logger"), "check", Path("whole")}, out, 60), 0) << ReadText(out);
}

TEST_F(LoggerCommandLine, RefusesALogOfAForeignTypeSet) {
  ExpectEverySubcommandRefuses({"foreign", "no hbmpc message"});
}

TEST_F(LoggerCommandLine, RefusesAMissingFile) {
  ExpectEverySubcommandRefuses({"missing", "cannot open"});
}

}  // namespace
}  // namespace hbmpc::logger
