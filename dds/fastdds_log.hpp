// Fast DDS's own log messages, routed into the project's log (common/log.hpp): one format on
// stderr ("<time> WARN fastdds: [category] message"), no terminal colour codes in files and
// pipes, and the level set by --log-level for both.
#pragma once

namespace mapunc::dds {

/// Replaces Fast DDS's stdout consumer by one that writes through LogLine: errors only (Fast
/// DDS's default), everything with --log-level debug. Idempotent; called before the first
/// participant is made.
void RouteFastDdsLog();

}  // namespace mapunc::dds
