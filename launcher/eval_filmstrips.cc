#include "launcher/eval_filmstrips.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

namespace hbmpc::launcher {
namespace {

namespace fs = std::filesystem;

std::string Text(const nlohmann::json& summary, const char* key) {
  const auto it = summary.find(key);
  return it != summary.end() && it->is_string() ? it->get<std::string>() : "?";
}

std::string Times(double seconds) {
  // The last state of an episode lies at its end; stay a protocol step inside it.
  const double end = std::max(0.0, seconds - 0.02);
  std::ostringstream out;
  out.precision(4);
  for (int i = 0; i < 4; ++i) out << (i ? "," : "") << end * i / 3.0;
  return out.str();
}

}  // namespace

std::string WriteFilmstrips(const ReportInput& input, const std::string& out_dir,
                            const std::string& viewer_binary) {
  // (task, planner, cost, protocol) → (seed, run index): the lowest seed with a log.
  std::map<std::tuple<std::string, std::string, std::string, std::string>,
           std::pair<int64_t, size_t>>
      chosen;
  for (size_t i = 0; i < input.runs.size(); ++i) {
    const nlohmann::json& s = input.summaries[i];
    if (s.is_null()) continue;
    if (!fs::exists(fs::path(out_dir) / "runs" / input.runs[i].id / "run.lcmlog")) continue;
    const auto key =
        std::make_tuple(Text(s, "task"), Text(s, "planner"), Text(s, "cost"), Text(s, "protocol"));
    const int64_t seed = s.value("seed", int64_t{0});
    const auto it = chosen.find(key);
    if (it == chosen.end() || seed < it->second.first) chosen[key] = {seed, i};
  }
  std::ostringstream md;
  md << "\n## Filmstrips\n\n";
  if (chosen.empty()) {
    md << "No run has a log to draw.\n";
    return md.str();
  }
  if (!fs::exists(viewer_binary)) {
    md << "Not drawn: no viewer at " << viewer_binary << ".\n";
    return md.str();
  }
  md << "The lowest seed of each task and method at four evenly spaced times (`viewer "
        "filmstrip`).\n\n";
  for (const auto& [key, chosen_run] : chosen) {
    const auto& [task, planner, cost, protocol] = key;
    const CampaignRun& run = input.runs[chosen_run.second];
    const nlohmann::json& s = input.summaries[chosen_run.second];
    const std::string name =
        "filmstrip_" + task + "_" + planner + "_" + cost + "_" + protocol + ".png";
    const fs::path png = fs::path(out_dir) / name;
    const fs::path log = fs::path(out_dir) / "runs" / run.id / "run.lcmlog";
    const fs::path viewer_log = fs::path(out_dir) / "runs" / run.id / "filmstrip.log";
    const std::string times = Times(s.value("sim_seconds", 0.0));
    const std::string command = "'" + viewer_binary + "' filmstrip '" + log.string() +
                                "' --times " + times + " --out '" + png.string() + "' > '" +
                                viewer_log.string() + "' 2>&1";
    fs::remove(png);
    const std::string title = task + ", " + planner + "/" + cost + ", " + protocol + ", seed " +
                              std::to_string(chosen_run.first) + " (t = " + times + " s)";
    if (std::system(command.c_str()) == 0 && fs::exists(png)) {
      md << "**" << title << "**\n\n![" << title << "](" << name << ")\n\n";
    } else {
      md << "**" << title << "**: not drawn; see runs/" << run.id << "/filmstrip.log\n\n";
    }
  }
  return md.str();
}

}  // namespace hbmpc::launcher
