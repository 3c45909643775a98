#pragma once
// One filmstrip per task and method (cost, planner, protocol) of a campaign, as the paper's Fig. 2:
// the lowest seed's DIR/runs/<id>/run.lcmlog drawn by `viewer filmstrip` at four evenly spaced sim
// times, written to DIR/filmstrip_<task>_<planner>_<cost>_<protocol>.png.

#include <string>

#include "launcher/eval_report.h"

namespace hbmpc::launcher {

// Renders what it can and returns the report's markdown section for it (a heading and one image
// per filmstrip, or a line saying why there are none). A viewer that cannot render here (no OpenGL,
// no viewer binary) is noted in the section, never fatal: the scores stand without pictures.
std::string WriteFilmstrips(const ReportInput& input, const std::string& out_dir,
                            const std::string& viewer_binary);

}  // namespace hbmpc::launcher
