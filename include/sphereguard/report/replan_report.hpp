#pragma once
// The page of `sphereguard replan`: the bridge page of the updated run, with the change drawn (the
// added environment spheres in their own colour, the old and the updated run's nozzle-tip paths)
// and a "What changed" table (docs/changes.md, "The replan's report").
#include <string>

#include "sphereguard/job/replan_job.hpp"
#include "sphereguard/report/html_report.hpp"

namespace sphereguard {

/// The whole page (offline, as bridge_report_html): the updated run's verdict, summary, plots and
/// 3D view, plus the added spheres, the old run's executed motion beside the updated one, and
/// what changed (replan_json: spheres added and removed, the swept lookup, what broke, what was
/// solved and planned again, timings). InputError for bad options.
std::string replan_report_html(const ReplanResult& result, const ReportOptions& options = {});

/// Stages report.html (replan_report_html), joints.svg and distances.svg of the updated run in
/// `set` (with add_replan_outputs: one set).
void add_replan_report(const ReplanResult& result, OutputSet& set,
                       const ReportOptions& options = {});

}  // namespace sphereguard
