#include "realtime_resources/realtime_resources.h"

#include <gtest/gtest.h>

#include <cerrno>
#include <map>

namespace hbmpc::realtime_resources {
namespace {

using Kind = Priority::Kind;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParsePriority, ReadsEachForm) {
  EXPECT_EQ(ParsePriority("none", "--priority"), Priority{});
  EXPECT_EQ(ParsePriority("nice:5", "--priority"), (Priority{Kind::kNice, 5}));
  EXPECT_EQ(ParsePriority("nice:-20", "--priority"), (Priority{Kind::kNice, -20}));
  EXPECT_EQ(ParsePriority("fifo:1", "--priority"), (Priority{Kind::kFifo, 1}));
  EXPECT_EQ(ParsePriority("fifo:99", "--priority"), (Priority{Kind::kFifo, 99}));
  EXPECT_EQ(ToString(Priority{Kind::kFifo, 50}), "fifo:50");
  EXPECT_EQ(ToString(Priority{Kind::kNice, -3}), "nice:-3");
  EXPECT_EQ(ToString(Priority{}), "none");
}

TEST(ParsePriority, RefusesWhatIsOutOfRangeOrMalformedNamingTheKey) {
  for (const char* bad : {"fifo:0", "fifo:100", "nice:20", "nice:-21", "fifo", "rr:5", "fifo:5x",
                          "", "fifo:", "FIFO:5", "nice:1.5"}) {
    const std::string error = ErrorOf([&] { ParsePriority(bad, "realtime_resources.priority"); });
    EXPECT_NE(error.find("realtime_resources.priority: '" + std::string(bad) + "'"),
              std::string::npos)
        << error;
    EXPECT_NE(error.find("fifo:N with N in [1, 99]"), std::string::npos) << error;
  }
}

TEST(ParseCpuList, ReadsListsAndRanges) {
  EXPECT_EQ(ParseCpuList("0,1", "--cpus"), (std::vector<int>{0, 1}));
  EXPECT_EQ(ParseCpuList("0-3", "--cpus"), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(ParseCpuList("3,0-1,1", "--cpus"), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(ParseCpuList("7", "--cpus"), (std::vector<int>{7}));
  EXPECT_EQ(FormatCpuList({0, 1, 2, 3, 5, 7, 8}), "0-3,5,7-8");
  EXPECT_EQ(FormatCpuList({}), "");
}

TEST(ParseCpuList, RefusesMalformedListsNamingTheFlag) {
  for (const char* bad :
       {"", "a", "1-0", "0,", ",0", "-1", "0-", "2000", "0-2000", "1--2", "0;1", " 0"}) {
    const std::string error = ErrorOf([&] { ParseCpuList(bad, "--cpus"); });
    EXPECT_EQ(error.rfind("--cpus: '" + std::string(bad) + "' is not a CPU list", 0), 0u)
        << "'" << bad << "': " << error;
  }
}

TEST(CheckCpusAllowed, NamesTheCpuAndTheAllowedSet) {
  EXPECT_EQ(ErrorOf([] { CheckCpusAllowed({0, 1}, {0, 1, 2}, "--cpus"); }), "");
  const std::string error = ErrorOf([] { CheckCpusAllowed({0, 5}, {0, 1}, "--cpus"); });
  EXPECT_EQ(error.rfind("--cpus: CPU 5 is not in this process's allowed set 0-1", 0), 0u) << error;
}

// A scheduler that grants or refuses each call, per thread.
struct FakeOs {
  struct Thread {
    std::string policy = "other";
    int fifo_priority = 0;
    int nice = 0;
    std::vector<int> cpus = {0, 1, 2, 3};
  };
  std::map<int, Thread> threads = {{0, {}}};  // 0: the calling thread
  int fifo_error = 0, nice_error = 0, affinity_error = 0, lock_error = 0;
  bool locked = false;

  SystemCalls Calls() {
    SystemCalls s;
    s.set_fifo = [this](int tid, int p) {
      if (fifo_error) return fifo_error;
      threads[tid].policy = "fifo";
      threads[tid].fifo_priority = p;
      return 0;
    };
    s.set_nice = [this](int tid, int n) {
      if (nice_error) return nice_error;
      threads[tid].nice = n;
      return 0;
    };
    s.set_affinity = [this](int tid, const std::vector<int>& cpus) {
      if (affinity_error) return affinity_error;
      threads[tid].cpus = cpus;
      return 0;
    };
    s.lock_all = [this] {
      if (lock_error) return lock_error;
      locked = true;
      return 0;
    };
    s.get_policy = [this](int tid, std::string* policy, int* p) {
      *policy = threads.at(tid).policy;
      *p = threads.at(tid).fifo_priority;
      return 0;
    };
    s.get_nice = [this](int tid, int* n) {
      *n = threads.at(tid).nice;
      return 0;
    };
    s.get_affinity = [this](int tid, std::vector<int>* cpus) {
      *cpus = threads.at(tid).cpus;
      return 0;
    };
    s.memory_locked = [this] { return locked; };
    s.tids = [this] {
      std::vector<int> tids;
      for (const auto& [tid, t] : threads) tids.push_back(tid);
      return tids;
    };
    s.memlock_limit = [] { return std::string("8192 KiB"); };
    return s;
  }
};

TEST(Apply, GrantsWhatIsPermittedAndReportsIt) {
  FakeOs os;
  const Granted g = Apply({Priority{Kind::kFifo, 50}, {1}, true}, os.Calls());
  EXPECT_EQ(g.policy, "fifo");
  EXPECT_EQ(g.fifo_priority, 50);
  EXPECT_EQ(g.cpus, std::vector<int>{1});
  EXPECT_TRUE(g.memory_locked);
  EXPECT_TRUE(g.warnings.empty());
  const nlohmann::json j = ToJson({Priority{Kind::kFifo, 50}, {1}, true}, g);
  EXPECT_EQ(j["requested"]["priority"], "fifo:50");
  EXPECT_EQ(j["requested"]["cpus"], "1");
  EXPECT_EQ(j["granted"]["policy"], "fifo");
  EXPECT_EQ(j["granted"]["fifo_priority"], 50);
  EXPECT_EQ(j["granted"]["cpus"], "1");
  EXPECT_EQ(j["granted"]["memory_locked"], true);
  EXPECT_TRUE(j["warnings"].empty());
}

TEST(Apply, DefaultRequestChangesNothing) {
  FakeOs os;
  os.fifo_error = os.nice_error = os.affinity_error = os.lock_error = EPERM;  // never called
  const Granted g = Apply({}, os.Calls());
  EXPECT_EQ(g.policy, "other");
  EXPECT_EQ(g.nice, 0);
  EXPECT_EQ(g.cpus, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_FALSE(g.memory_locked);
  EXPECT_TRUE(g.warnings.empty());
}

TEST(Apply, RefusedFifoFallsBackToNiceSayingWhy) {
  FakeOs os;
  os.fifo_error = EPERM;
  const Granted g = Apply({Priority{Kind::kFifo, 50}, {}, false}, os.Calls());
  EXPECT_EQ(g.policy, "other");
  EXPECT_EQ(g.nice, kFallbackNice);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_EQ(g.warnings[0],
            "--priority fifo:50: SCHED_FIFO refused, EPERM (Operation not permitted): needs "
            "root, CAP_SYS_NICE or `ulimit -r 50`; fell back to nice -10");
}

TEST(Apply, RefusedFifoAndNiceKeepTheInheritedScheduling) {
  FakeOs os;
  os.fifo_error = EPERM;
  os.nice_error = EACCES;
  const Granted g = Apply({Priority{Kind::kFifo, 50}, {}, false}, os.Calls());
  EXPECT_EQ(g.policy, "other");
  EXPECT_EQ(g.nice, 0);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("fell back to nice -10, refused too (EACCES"), std::string::npos)
      << g.warnings[0];
  EXPECT_NE(g.warnings[0].find("the inherited scheduling stays"), std::string::npos);
}

TEST(Apply, RefusedNiceAndAffinityAreWarnings) {
  FakeOs os;
  os.nice_error = EACCES;
  os.affinity_error = EINVAL;
  const Granted g = Apply({Priority{Kind::kNice, -5}, {3}, false}, os.Calls());
  EXPECT_EQ(g.nice, 0);
  EXPECT_EQ(g.cpus, (std::vector<int>{0, 1, 2, 3}));
  ASSERT_EQ(g.warnings.size(), 2u);
  EXPECT_EQ(g.warnings[0].rfind("--priority nice:-5: refused, EACCES", 0), 0u) << g.warnings[0];
  EXPECT_EQ(g.warnings[1].rfind("--cpus 3: refused, EINVAL", 0), 0u) << g.warnings[1];
}

TEST(Apply, FailedLockNamesErrnoAndTheUlimitFix) {
  FakeOs os;
  os.lock_error = ENOMEM;
  const Granted g = Apply({Priority{}, {}, true}, os.Calls());
  EXPECT_FALSE(g.memory_locked);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_NE(g.warnings[0].find("--lock-memory: mlockall(MCL_CURRENT | MCL_FUTURE) failed, ENOMEM"),
            std::string::npos)
      << g.warnings[0];
  EXPECT_NE(g.warnings[0].find("RLIMIT_MEMLOCK is 8192 KiB"), std::string::npos);
  EXPECT_NE(g.warnings[0].find("ulimit -l unlimited"), std::string::npos);
}

TEST(ReadThreads, NamesAThreadThatDidNotInherit) {
  FakeOs os;
  os.threads[0] = {"fifo", 50, 0, {1}};
  os.threads[101] = os.threads[0];
  os.threads[102] = {"other", 0, 0, {1}};  // started before Apply
  const nlohmann::json j = ReadThreads(os.Calls());
  EXPECT_EQ(j["threads"], 3);
  EXPECT_EQ(j["threads_alike"], 2);
  EXPECT_EQ(j["threads_different"], nlohmann::json::array({102}));
}

TEST(FindReport, ReadsTheFirstReportLineOfALog) {
  const std::string log =
      "[2026-12-21 17:00:00.000] [info] command line: x\n"
      "[2026-12-21 17:00:00.001] [info] sim_server: realtime resources: {\"granted\": "
      "{\"policy\": \"fifo\"}}\n"
      "[2026-12-21 17:00:00.002] [info] sim_server: realtime resources: {\"later\": 1}\n";
  EXPECT_EQ(FindReport(log), nlohmann::json::parse(R"({"granted": {"policy": "fifo"}})"));
  EXPECT_TRUE(FindReport("no report here\n").is_null());
  EXPECT_TRUE(FindReport("realtime resources: {not json\n").is_null());
}

TEST(Linux, ReadsTheCallingThreadAndADefaultRequestWarnsOfNothing) {
  const Granted g = Apply({});
  EXPECT_TRUE(g.warnings.empty());
  EXPECT_EQ(g.cpus, AllowedCpus());
  EXPECT_FALSE(g.cpus.empty());
  EXPECT_FALSE(g.policy.empty());
  const nlohmann::json threads = ReadThreads();
  EXPECT_GE(threads["threads"].get<int>(), 1);
  EXPECT_EQ(threads["threads_alike"], threads["threads"]);
}

}  // namespace
}  // namespace hbmpc::realtime_resources
