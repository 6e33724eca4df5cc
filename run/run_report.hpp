// The table `mapunc run` prints at the end, from its summary.json: rates per
// topic, latency, the map's scores and the prediction rows with and without
// map uncertainty. A figure the summary lacks is printed as "-".
#pragma once

#include <cstdio>
#include <nlohmann/json.hpp>

namespace mapunc::run {

void PrintRunReport(const nlohmann::json& summary, std::FILE* out);

}  // namespace mapunc::run
