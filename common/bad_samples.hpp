// Named malformed inputs: each case is one way a sample on the wire breaks
// the contract (docs/robustness.md). The bridge plays them during a soak's
// `corrupt` fault, and `mapunc topic pub-bad` spoils images with the same
// JPEG rewrites. Plain data in, plain data out: no DDS here (the tracks cases
// spoil IDL messages: dds/bad_samples.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/agent_types.hpp"

namespace mapunc {

enum class BadImageCase {
  kNotJpeg,        // bytes that are no JPEG at all
  kTruncated,      // the first half of the file: no end-of-image marker
  kHugeHeader,     // the frame header claims 30000 x 30000 pixels (a decompression bomb)
  kCorruptMiddle,  // entropy-coded data overwritten, every marker intact
};

enum class BadTracksCase {
  kNanPosition,    // every agent's x is NaN
  kInfVelocity,    // every agent's vx is +inf
  kHugePosition,   // every agent at x = 1e300 (finite, implausible)
  kTooManyAgents,  // more agents than the IDL bound (1024)
};

/// Case names as plans and commands spell them ("not_jpeg", "truncated", ...).
const std::vector<std::string>& BadImageCaseNames();
const std::vector<std::string>& BadTracksCaseNames();
std::optional<BadImageCase> ParseBadImageCase(const std::string& name);
std::optional<BadTracksCase> ParseBadTracksCase(const std::string& name);

/// Turns a valid JPEG (the recorded bytes) into the case, in place; false (and
/// `jpeg` unchanged) when it lacks what the case rewrites (a frame header, a scan).
bool MakeBadJpeg(BadImageCase c, std::vector<uint8_t>& jpeg);

/// Overwrites the size in a baseline or progressive JPEG's start-of-frame
/// header (found by walking the markers); false if there is none.
bool ClaimJpegFrameSize(std::vector<uint8_t>& jpeg, int width, int height);

}  // namespace mapunc
