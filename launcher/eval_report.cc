#include "launcher/eval_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "launcher/eval.h"
#include "scenario/scenario.h"

namespace hbmpc::launcher {
namespace {

namespace fs = std::filesystem;

std::string Fixed(double value, int digits = 1) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

// A method is the planner and cost, plus any axis value that is not the task or the seed.
std::string MethodOf(const CampaignRun& run, const nlohmann::json& summary) {
  std::string method = summary.value("planner", "?") + "/" + summary.value("cost", "?");
  for (const auto& [key, value] : run.axis_values) {
    if (key == "base") {
      method += " base=" + fs::path(value).stem().string();
    } else if (key != "task" && key != "seed" && key != "planner" && key != "cost") {
      method += " " + key + "=" + value;
    }
  }
  return method;
}

// A Robustness line: what a perturbation's magnitudes are compared within.
std::string LineOf(const CampaignRun& run, const nlohmann::json& summary) {
  const auto base = run.axis_values.find("base");
  std::string line = base != run.axis_values.end()
                         ? fs::path(base->second).stem().string()
                         : summary.value("task", "?") +
                               (summary.value("clock", "") == "realtime" ? " realtime" : "");
  std::set<std::string> varied;  // the keys a point of this run varies
  for (const SweepPoint& p : run.points) varied.insert(p.key);
  for (const auto& [key, value] : run.axis_values) {
    if (key != "task" && key != "seed" && key != "base" && !varied.count(key)) {
      line += " " + key + "=" + value;
    }
  }
  return line;
}

double Number(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? v : std::numeric_limits<double>::quiet_NaN();
}

struct Group {
  std::string task, method;
  std::vector<const nlohmann::json*> summaries;
};

// Groups in the order their first run appears in the campaign.
std::vector<Group> Groups(const ReportInput& input) {
  std::vector<Group> groups;
  for (size_t i = 0; i < input.runs.size(); ++i) {
    const nlohmann::json& s = input.summaries[i];
    if (s.is_null()) continue;
    const std::string task = s.value("task", "?"), method = MethodOf(input.runs[i], s);
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return g.task == task && g.method == method; });
    if (it == groups.end()) it = groups.insert(groups.end(), {task, method, {}});
    it->summaries.push_back(&s);
  }
  return groups;
}

std::vector<double> Field(const Group& g, const char* key) {
  std::vector<double> out;
  for (const auto* s : g.summaries) out.push_back(s->value(key, 0.0));
  return out;
}

std::vector<double> HumanoidBenchScores(const Group& g) {
  std::vector<double> out;
  for (const auto* s : g.summaries) out.push_back(HumanoidBenchEpisodeScore(*s));
  return out;
}

std::vector<double> PlannerSecondsPerEpisode(const Group& g) {
  std::vector<double> out;
  for (const auto* s : g.summaries) {
    out.push_back(s->value("planner_iterations", 0.0) * s->value("planner_ms_median", 0.0) / 1000);
  }
  return out;
}

}  // namespace

Spread SpreadOf(std::vector<double> values) {
  Spread s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(values.size() - 1);
    const size_t lo = static_cast<size_t>(pos);
    const size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  s.min = values.front();
  s.max = values.back();
  s.median = quantile(0.5);
  s.q1 = quantile(0.25);
  s.q3 = quantile(0.75);
  return s;
}

double HumanoidBenchEpisodeScore(const nlohmann::json& summary) {
  const double steps = summary.value("env_steps", 0.0);
  if (steps <= kHumanoidBenchEpisodeSteps) return summary.value("score", 0.0);
  const nlohmann::json rewards = summary.value("rewards", nlohmann::json::array());
  if (rewards.size() < static_cast<size_t>(kHumanoidBenchEpisodeSteps)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double sum = 0;
  for (int k = 0; k < kHumanoidBenchEpisodeSteps; ++k) sum += rewards[k].get<double>();
  return sum;
}

double SuccessBar(const std::string& task) {
  if (task == "stand") return 800;
  if (task == "walk" || task == "push") return 700;
  return 0;
}

double PublishedRlScore(const std::string& task) {
  if (task == "stand") return 848;  // SimbaV2, 1M steps
  if (task == "walk") return 846;   // SimbaV2
  if (task == "push") return 519;   // DreamerV3 mean, 10M steps
  return 0;
}

ReferencePlannerSeconds ReferencePlannerTime(const std::string& task) {
  if (task == "walk") return {1484.33, 1779};
  if (task == "stand") return {55.16, 100};
  if (task == "push") return {38.93, 60};
  return {};
}

std::string PlantText(const nlohmann::json& plant) {
  if (!plant.is_object()) return "nominal";
  // Shortest text that reads back as the same double, as the summary holds it.
  auto number = [](const nlohmann::json& v) { return v.dump(); };
  std::string text;
  auto add = [&](const std::string& part) { text += (text.empty() ? "" : ", ") + part; };
  for (const auto& [key, value] : plant.items()) {
    if (value.is_null()) continue;
    if (key == "payload") {
      const nlohmann::json pos = value.value("pos", nlohmann::json::array({0, 0, 0}));
      std::string at;
      for (const auto& x : pos) at += (at.empty() ? "" : ", ") + number(x);
      add("payload " + number(value.value("mass", nlohmann::json(0.0))) + " kg on " +
          value.value("body", std::string("?")) + " at (" + at + ")");
    } else if (key == "servo_gain_scale") {
      for (const auto& [group, scale] : value.items()) {
        add("servo_gain_scale." + group + " " + number(scale));
      }
    } else if (value.is_number() && key.size() > 6 && key.substr(key.size() - 6) == "_scale") {
      if (value.get<double>() != 1.0) add(key + " " + number(value));
    } else {
      add(key + " " + number(value));
    }
  }
  return text.empty() ? "nominal" : text;
}

std::string MarkdownTable(const std::vector<std::string>& header,
                          const std::vector<std::vector<std::string>>& rows) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const auto& c : cells) out += " " + c + " |";
    return out + "\n";
  };
  std::string out = line(header);
  out += line(std::vector<std::string>(header.size(), "---"));
  for (const auto& row : rows) {
    if (row.size() != header.size()) throw std::logic_error("markdown row of the wrong width");
    out += line(row);
  }
  return out;
}

ReportInput ReadRuns(const Campaign& campaign, const std::vector<CampaignRun>& runs,
                     const std::string& out_dir) {
  ReportInput input{campaign.name, runs, {}};
  for (const CampaignRun& run : runs) {
    // A run that was stopped or aborted is not a result: the report lists it with the missing ones.
    nlohmann::json summary =
        ReadResultSummary((fs::path(out_dir) / "runs" / run.id / "summary.json").string());
    // A planner that publishes no status (the scripted stand-in) leaves the summary's name empty.
    if (!summary.is_null() && summary.value("planner", "").empty()) {
      summary["planner"] = scenario::LoadScenario(run.base, run.overrides).planner;
    }
    const fs::path trace = fs::path(out_dir) / "runs" / run.id / "estimation_trace.json";
    nlohmann::json estimation;
    if (!summary.is_null() && fs::exists(trace)) {
      std::ifstream in(trace);
      estimation = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
      if (estimation.is_discarded()) estimation = nullptr;
    }
    input.summaries.push_back(std::move(summary));
    input.estimation_traces.push_back(std::move(estimation));
  }
  return input;
}

std::vector<std::vector<std::string>> EstimationRows(const ReportInput& input) {
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < input.runs.size(); ++i) {
    const nlohmann::json& s = input.summaries[i];
    if (s.is_null() || !s.contains("estimation_error")) continue;
    const nlohmann::json& e = s["estimation_error"];
    auto figure = [&](const char* name, const char* stat, double scale, int digits) {
      const nlohmann::json* f = e.contains(name) ? &e[name] : nullptr;
      return f && f->contains(stat) ? Fixed(scale * (*f)[stat].get<double>(), digits) : "?";
    };
    rows.push_back(
        {input.runs[i].id, s.value("task", "?"), MethodOf(input.runs[i], s),
         s.contains("seed") ? s["seed"].dump() : "?",
         e.contains("matched") ? e["matched"].dump() : "?",
         figure("base_position_m", "rms", 100, 2), figure("base_position_m", "max", 100, 2),
         figure("base_height_m", "rms", 100, 2), figure("orientation_deg", "rms", 1, 2),
         figure("orientation_deg", "max", 1, 2), figure("base_linear_velocity_mps", "rms", 1, 3),
         figure("base_linear_velocity_mps", "max", 1, 3),
         figure("base_angular_velocity_radps", "rms", 1, 3),
         figure("base_angular_velocity_radps", "max", 1, 3),
         figure("joint_velocity_radps", "rms", 1, 3)});
  }
  return rows;
}

std::vector<RobustnessTable> Robustness(const ReportInput& input) {
  std::vector<RobustnessTable> tables;
  // Points first gathered per table, line and magnitude, in campaign order.
  std::vector<std::vector<std::vector<std::vector<const nlohmann::json*>>>> runs_at;
  for (size_t i = 0; i < input.runs.size(); ++i) {
    const nlohmann::json& s = input.summaries[i];
    if (s.is_null()) continue;
    for (const SweepPoint& point : input.runs[i].points) {
      auto t = std::find_if(tables.begin(), tables.end(), [&](const RobustnessTable& table) {
        return table.perturbation == point.sweep;
      });
      if (t == tables.end()) {
        std::string file = "robustness_" + point.sweep + ".png";
        for (char& c : file) c = std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '_';
        t = tables.insert(tables.end(), {point.sweep, point.key, file, {}});
        runs_at.emplace_back();
      }
      auto& table_runs = runs_at[static_cast<size_t>(t - tables.begin())];
      const std::string name = LineOf(input.runs[i], s);
      auto l = std::find_if(t->lines.begin(), t->lines.end(),
                            [&](const RobustnessLine& line) { return line.line == name; });
      if (l == t->lines.end()) {
        l = t->lines.insert(t->lines.end(),
                            {name, s.value("task", "?"), s.value("clock", "?"), {}});
        table_runs.emplace_back();
      }
      auto& line_runs = table_runs[static_cast<size_t>(l - t->lines.begin())];
      auto p = std::find_if(l->points.begin(), l->points.end(),
                            [&](const RobustnessPoint& q) { return q.value == point.value; });
      if (p == l->points.end()) {
        RobustnessPoint fresh;
        fresh.value = point.value;
        fresh.magnitude = Number(point.value);
        p = l->points.insert(l->points.end(), fresh);
        line_runs.emplace_back();
      }
      line_runs[static_cast<size_t>(p - l->points.begin())].push_back(&s);
    }
  }
  std::vector<bool> differs(tables.size(), false);
  for (size_t t = 0; t < tables.size(); ++t) {
    for (size_t l = 0; l < tables[t].lines.size(); ++l) {
      RobustnessLine& line = tables[t].lines[l];
      for (size_t p = 0; p < line.points.size(); ++p) {
        RobustnessPoint& point = line.points[p];
        std::vector<double> scores;
        for (const nlohmann::json* s : runs_at[t][l][p]) {
          ++point.runs;
          point.falls += s->value("fell", false);
          point.successes += s->value("success", false);
          scores.push_back(s->value("score", 0.0));
          const nlohmann::json d = s->value("disturbances", nlohmann::json());
          if (!d.is_object()) continue;
          point.has_disturbances = true;
          point.disturbances += d.value("applied", 0);
          point.falls_within_3s += d.value("falls_within_3s", 0);
          point.largest_impulse = std::max(point.largest_impulse, d.value("largest_impulse", 0.0));
          point.largest_impulse_survived =
              std::max(point.largest_impulse_survived, d.value("largest_impulse_survived", 0.0));
        }
        point.score = SpreadOf(scores);
      }
      differs[t] = differs[t] || line.points.size() >= 2;
      const bool numeric = std::none_of(line.points.begin(), line.points.end(),
                                        [](const auto& q) { return std::isnan(q.magnitude); });
      if (numeric) {
        std::stable_sort(line.points.begin(), line.points.end(),
                         [](const auto& a, const auto& b) { return a.magnitude < b.magnitude; });
      }
    }
  }
  // A perturbation seen at one magnitude only (a campaign part done) compares nothing yet.
  std::vector<RobustnessTable> compared;
  for (size_t t = 0; t < tables.size(); ++t) {
    if (differs[t]) compared.push_back(std::move(tables[t]));
  }
  return compared;
}

std::string ReportMarkdown(const ReportInput& input, const std::vector<std::string>& figures) {
  const std::vector<Group> groups = Groups(input);
  std::string missing;
  int done = 0;
  for (size_t i = 0; i < input.runs.size(); ++i) {
    if (input.summaries[i].is_null()) {
      missing += (missing.empty() ? "" : ", ") + input.runs[i].id;
    } else {
      ++done;
    }
  }
  std::string md = "# Campaign " + input.campaign_name + "\n\n" + std::to_string(done) + " of " +
                   std::to_string(input.runs.size()) + " runs done" +
                   (missing.empty() ? "." : "; not done: " + missing + ".") + "\n\n";
  auto figure = [&](const std::string& file, const std::string& caption) {
    const bool made = std::find(figures.begin(), figures.end(), file) != figures.end();
    return made ? "![" + caption + "](" + file + ")\n\n"
                : "(" + file + " not made: needs python3-matplotlib and matching runs)\n\n";
  };

  md +=
      "## Fig. 1 — scores per task and method\n\nMedian and spread over seeds of the "
      "HumanoidBench score: the sum of rewards over HumanoidBench's episode of 1000 env steps. A "
      "longer episode (the paper's 8 s Walk, 4000 per-step rewards) is scored over its first 1000 "
      "steps, where HumanoidBench's episode ends, and whole under *episode median*. *≥ bar* counts "
      "scores at or above HumanoidBench's success bar; *best RL* is the best published RL score "
      "(SimbaV2 for Stand and Walk, DreamerV3 for Push).\n\n";
  std::vector<std::vector<std::string>> rows;
  for (const Group& g : groups) {
    const std::vector<double> scores = HumanoidBenchScores(g);
    const Spread s = SpreadOf(scores);
    int above = 0, falls = 0, successes = 0;
    for (double score : scores) above += score >= SuccessBar(g.task);
    for (const auto* j : g.summaries) {
      falls += j->value("fell", false);
      successes += j->value("success", false);
    }
    rows.push_back({g.task, g.method, std::to_string(s.n), Fixed(s.median), Fixed(s.min),
                    Fixed(s.max), Fixed(s.q1) + "–" + Fixed(s.q3),
                    std::to_string(above) + "/" + std::to_string(s.n) + " (bar " +
                        Fixed(SuccessBar(g.task), 0) + ")",
                    std::to_string(falls), std::to_string(successes),
                    Fixed(PublishedRlScore(g.task), 0), Fixed(SpreadOf(Field(g, "score")).median)});
  }
  md += MarkdownTable({"task", "method", "seeds", "median", "min", "max", "IQR", "≥ bar", "falls",
                       "successes", "best RL", "episode median"},
                      rows);
  md += "\n";
  md += figure("fig1_scores.png", "scores per task and method");

  md +=
      "## Fig. 3 — Walk reward over time, shaped vs hb\n\nPer-step reward, median and "
      "interquartile band over seeds.\n\n";
  md += figure("fig3_walk_reward.png", "walk reward over time");

  md +=
      "## Table 1 — smoothness\n\nMean squared hinge-joint velocity (rad²/s²) over the "
      "episode; lower is smoother.\n\n";
  rows.clear();
  for (const Group& g : groups) {
    const Spread s = SpreadOf(Field(g, "smoothness"));
    rows.push_back({g.task, g.method, std::to_string(s.n), Fixed(s.median, 3), Fixed(s.min, 3),
                    Fixed(s.max, 3)});
  }
  md += MarkdownTable({"task", "method", "seeds", "median", "min", "max"}, rows);

  // Which plant each run's sim ran (the planner's model is always the shipped scene), when any
  // run's differs from the shipped one: the score of a perturbation beside the nominal runs.
  rows.clear();
  bool any_plant = false;
  for (size_t i = 0; i < input.runs.size(); ++i) {
    const nlohmann::json& s = input.summaries[i];
    if (s.is_null()) continue;
    const std::string plant = PlantText(s.value("plant", nlohmann::json()));
    any_plant |= plant != "nominal";
    const bool fell = s.value("fell", false);
    rows.push_back({input.runs[i].id, s.value("task", "?"), MethodOf(input.runs[i], s),
                    s.contains("seed") ? s["seed"].dump() : "?", plant,
                    Fixed(s.value("score", 0.0)),
                    fell ? "at " + Fixed(s.value("fall_time", 0.0), 2) + " s" : "no"});
  }
  if (any_plant) {
    md +=
        "\n## Plant — what each run's sim ran\n\nThe sim's plant (plant/README.md; every value "
        "drawn for the run, from its summary.json); the planner planned on the shipped scene "
        "throughout.\n\n";
    md += MarkdownTable({"run", "task", "method", "seed", "plant", "episode score", "fall"}, rows);
  }

  const std::vector<RobustnessTable> robustness = Robustness(input);
  if (!robustness.empty()) {
    md +=
        "\n## Robustness — falls, successes and score against each perturbation\n\nPer "
        "perturbation (a campaign sweep, or an axis over a plant, disturbance or latency key), "
        "per line (task and clock, or the base scenario; the planner always plans on the shipped "
        "scene) and magnitude: the runs, how many fell, how many reached the goal (Push), the "
        "median episode score with its range, and the disturbances the sims applied "
        "(summary.json's `disturbances`: how many, falls within 3 s after one, the largest "
        "impulse survived; – where the runs had none). An unperturbed run stands at each sweep's "
        "nominal magnitude.\n\n";
    for (const RobustnessTable& table : robustness) {
      md += "### " + table.perturbation + " (`" + table.key + "`)\n\n";
      rows.clear();
      for (const RobustnessLine& line : table.lines) {
        for (const RobustnessPoint& p : line.points) {
          const bool push = line.task == "push";
          rows.push_back({line.line, p.value, std::to_string(p.runs), std::to_string(p.falls),
                          Fixed(static_cast<double>(p.falls) / std::max(1, p.runs), 2),
                          push ? std::to_string(p.successes) + "/" + std::to_string(p.runs) : "–",
                          Fixed(p.score.median), Fixed(p.score.min) + "–" + Fixed(p.score.max),
                          p.has_disturbances ? std::to_string(p.disturbances) : "–",
                          p.has_disturbances ? std::to_string(p.falls_within_3s) : "–",
                          p.has_disturbances ? Fixed(p.largest_impulse_survived) : "–"});
        }
      }
      md += MarkdownTable(
          {"line", "magnitude", "runs", "falls", "fall rate", "successes", "median score",
           "min–max", "disturbances", "falls ≤ 3 s after one", "largest survived N·s"},
          rows);
      md += "\n";
      md += figure(table.figure, table.perturbation + ": fall rate and median score");
    }
  }

  if (const auto estimation = EstimationRows(input); !estimation.empty()) {
    md +=
        "\n## Estimation — the planner's state estimate against the sim's truth\n\nRuns on "
        "`state_source: estimator`: the estimator's trusted estimates matched to the sim's true "
        "states of the same physics step (summary.json's `estimation_error`, "
        "logger/estimation_error.h). The score is the truth's.\n\n";
    md +=
        MarkdownTable({"run", "task", "method", "seed", "steps", "position RMS cm",
                       "position max cm", "height RMS cm", "orientation RMS °", "orientation max °",
                       "velocity RMS m/s", "velocity max m/s", "angular velocity RMS rad/s",
                       "angular velocity max rad/s", "joint velocity RMS rad/s"},
                      estimation);
    md += "\n";
    md += figure("estimation.png",
                 "estimate against truth: base height, forward velocity, roll and pitch");
  }

  md +=
      "\n## Table 2 — planner time per episode\n\nWall clock, so it varies with the machine and "
      "its load: planner iterations × median ms per iteration. For scale, at the paper's fixed "
      "iterations (campaigns/paper.yaml): the paper's times on a MacBook Air M1, and a reference "
      "MPC implementation's on a 2-core machine like this one with 2 threads.\n\n";
  rows.clear();
  for (const Group& g : groups) {
    const Spread s = SpreadOf(PlannerSecondsPerEpisode(g));
    const Spread ms = SpreadOf(Field(g, "planner_ms_median"));
    const ReferencePlannerSeconds ref = ReferencePlannerTime(g.task);
    rows.push_back(
        {g.task, g.method, std::to_string(s.n), Fixed(s.median, 2), Fixed(s.min, 2),
         Fixed(s.max, 2), Fixed(ms.median, 2), Fixed(ref.paper_m1, 0),
         Fixed(ref.reference_two_threads, 0),
         ref.reference_two_threads > 0 ? Fixed(s.median / ref.reference_two_threads, 2) : "–"});
  }
  md += MarkdownTable({"task", "method", "seeds", "median s", "min s", "max s", "ms/iteration",
                       "paper M1 s", "reference 2 threads s", "median / reference"},
                      rows);
  return md;
}

nlohmann::json ReportData(const ReportInput& input) {
  nlohmann::json data = {{"name", input.campaign_name}, {"groups", nlohmann::json::array()}};
  for (const Group& g : Groups(input)) {
    nlohmann::json group = {{"task", g.task},
                            {"method", g.method},
                            {"cost", g.summaries.front()->value("cost", "?")},
                            {"bar", SuccessBar(g.task)},
                            {"best_rl", PublishedRlScore(g.task)},
                            {"scores", HumanoidBenchScores(g)},
                            {"episode_scores", Field(g, "score")},
                            {"rewards", nlohmann::json::array()},
                            {"step_seconds", nlohmann::json::array()}};
    for (const auto* s : g.summaries) {
      const auto& rewards = s->contains("rewards") ? (*s)["rewards"] : nlohmann::json::array();
      group["rewards"].push_back(rewards);
      group["step_seconds"].push_back(rewards.empty() ? 0.0
                                                      : s->value("sim_seconds", 0.0) /
                                                            static_cast<double>(rewards.size()));
    }
    data["groups"].push_back(group);
  }
  data["robustness"] = nlohmann::json::array();
  for (const RobustnessTable& table : Robustness(input)) {
    nlohmann::json t = {{"perturbation", table.perturbation},
                        {"key", table.key},
                        {"figure", table.figure},
                        {"lines", nlohmann::json::array()}};
    for (const RobustnessLine& line : table.lines) {
      nlohmann::json l = {{"line", line.line},
                          {"task", line.task},
                          {"clock", line.clock},
                          {"points", nlohmann::json::array()}};
      for (const RobustnessPoint& p : line.points) {
        l["points"].push_back(
            {{"value", p.value},
             {"magnitude",
              std::isnan(p.magnitude) ? nlohmann::json() : nlohmann::json(p.magnitude)},
             {"runs", p.runs},
             {"falls", p.falls},
             {"fall_rate", static_cast<double>(p.falls) / std::max(1, p.runs)},
             {"successes", p.successes},
             {"median_score", p.score.median},
             {"min_score", p.score.min},
             {"max_score", p.score.max},
             {"disturbances", p.has_disturbances ? nlohmann::json(p.disturbances) : nullptr},
             {"falls_within_3s", p.has_disturbances ? nlohmann::json(p.falls_within_3s) : nullptr},
             {"largest_impulse_survived",
              p.has_disturbances ? nlohmann::json(p.largest_impulse_survived) : nullptr}});
      }
      t["lines"].push_back(l);
    }
    data["robustness"].push_back(t);
  }
  // The first run of each task with an estimation trace, for the estimation plot.
  data["estimation"] = nlohmann::json::array();
  std::set<std::string> traced;
  for (size_t i = 0; i < input.estimation_traces.size() && i < input.runs.size(); ++i) {
    const nlohmann::json& trace = input.estimation_traces[i];
    const nlohmann::json& s = input.summaries[i];
    if (trace.is_null() || s.is_null() || !trace.contains("time")) continue;
    const std::string task = s.value("task", "?");
    if (!traced.insert(task).second) continue;
    data["estimation"].push_back({{"run", input.runs[i].id},
                                  {"task", task},
                                  {"method", MethodOf(input.runs[i], s)},
                                  {"trace", trace}});
  }
  return data;
}

std::string WriteReport(const ReportInput& input, const std::string& out_dir,
                        const std::string& plot_script) {
  const fs::path dir(out_dir);
  fs::create_directories(dir);
  const nlohmann::json data = ReportData(input);
  std::ofstream(dir / "report_data.json") << data.dump(1) << "\n";
  std::vector<std::string> figures;
  std::vector<std::string> made = {"fig1_scores.png", "fig3_walk_reward.png"};
  for (const auto& table : data["robustness"]) made.push_back(table["figure"]);
  if (!data["estimation"].empty()) made.push_back("estimation.png");
  // Debian's matplotlib lives with the system interpreter, not with any python3 earlier on PATH.
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string command = python + " '" + plot_script + "' '" +
                              (dir / "report_data.json").string() + "' '" + dir.string() + "' > '" +
                              (dir / "plots.log").string() + "' 2>&1";
  for (const std::string& f : made) fs::remove(dir / f);
  if (fs::exists(plot_script) && std::system(command.c_str()) == 0) {
    for (const std::string& f : made) {
      if (fs::exists(dir / f)) figures.push_back(f);
    }
  }
  const fs::path report = dir / "report.md";
  std::ofstream(report) << ReportMarkdown(input, figures);
  return report.string();
}

}  // namespace hbmpc::launcher
