// The soak's plots from its record: OUT/rss.png (RSS per service),
// OUT/latency.png (end-to-end latency) and OUT/rates.png (rate per topic in
// 5 s bins), time on x, every fault shaded and named (viz/time_chart.hpp).
#pragma once

#include <string>
#include <vector>

#include "run/soak_record.hpp"

namespace mapunc::run {

/// Writes the three PNGs into out_dir; returns their paths (throws
/// std::runtime_error when one cannot be written).
std::vector<std::string> DrawSoakPlots(const SoakRecord& r, const std::string& out_dir);

}  // namespace mapunc::run
