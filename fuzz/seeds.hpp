// Seed inputs of each fuzz target, made from the project's own generated data
// (synthetic samples of every IDL type, rendered JPEGs, the shipped configs,
// nuScenes-shaped tables), so nothing large is committed: scripts/fuzz writes
// them out as the starting corpus, and the regression tests replay them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mapunc::fuzz {

/// The fuzz targets, as scripts/fuzz and the tests name them.
const std::vector<std::string>& TargetNames();

/// Seeds of `target`; `source_dir` is the repository (for configs/*.yaml).
std::vector<std::vector<uint8_t>> SeedsFor(const std::string& target,
                                           const std::string& source_dir);

}  // namespace mapunc::fuzz
