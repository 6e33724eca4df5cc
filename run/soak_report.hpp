// The figures of a soak from what it saw (soak_record.hpp): OUT/soak.json
// with the keys the issue names (a contract), the per-minute rows of
// OUT/soak.csv, and each fault's detection and recovery.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "run/soak_record.hpp"

namespace mapunc::run {

/// A fault recovers when a map-based prediction arrives within this long
/// after its end.
constexpr double kRecoveryLimitS = 2.0;

/// The services (health names, "mapunc-mapper") whose input a fault takes
/// away or spoils: the mapper's images (drop_camera, corrupt images), the
/// predictor's map (mapper killed or stopped) or tracks (corrupt tracks),
/// both for a bridge fault; none for the predictor, which no service reads.
std::vector<std::string> Dependants(const FaultRecord& f);
/// First non-OK health report of a dependant from the fault's start to
/// kRecoveryAllowanceS after its end.
std::optional<double> DetectedAt(const SoakRecord& r, const FaultRecord& f);
/// First prediction with map_used at or after the fault's end.
std::optional<double> RecoveredAt(const SoakRecord& r, const FaultRecord& f);

/// One line per fault for the log: when it was detected, the first map and
/// the first map-based prediction after its end, relative to its start/end.
std::string DescribeFaults(const SoakRecord& r);

/// soak.json: duration_s, crashes, restarts.<service>, lost.<topic>,
/// lost_in_faults.<topic>, rate_hz.<topic>.{min,p50},
/// latency_ms.end_to_end.{p50,p99,max}, rss_mb.<service>.{start,end,max},
/// rss_growth_mb_per_h.<service>, cpu_pct.<service>.p50, faults[], ok.
/// Figures with nothing to compute them from are null. ok: no crash, nothing
/// lost outside the fault windows, every fault recovered within
/// kRecoveryLimitS, and no map or prediction that broke the contract.
nlohmann::json BuildSoakJson(const SoakRecord& r);

/// soak.csv: a header line, then one row per minute (the last may be shorter).
std::string BuildSoakCsv(const SoakRecord& r);

}  // namespace mapunc::run
