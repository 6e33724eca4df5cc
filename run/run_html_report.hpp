// RUN_DIR/index.html: a run's summary for a browser — the tables of the text report (rates,
// latency, map and prediction scores, how each process ended), the figures and the animation
// as a flip-book of its JPEG frames. Paths are written relative to the run directory, so the
// directory can be moved or served as it is.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace mapunc::run {

/// The page's HTML for `summary` (summary.json of a run in `run_dir`).
std::string RenderHtmlReport(const nlohmann::json& summary, const std::string& run_dir);

/// Writes RUN_DIR/index.html; returns its path. Throws std::runtime_error when it cannot.
std::string WriteHtmlReport(const nlohmann::json& summary, const std::string& run_dir);

}  // namespace mapunc::run
