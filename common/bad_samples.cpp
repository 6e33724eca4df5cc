#include "common/bad_samples.hpp"

#include <algorithm>
#include <limits>

namespace mapunc {
namespace {

template <class E>
std::optional<E> ByName(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<E>(it - names.begin());
}

// Rewrites the size in the first start-of-frame segment (FF C0..C3: length,
// precision, height, width).
void ClaimFrameSize(std::vector<uint8_t>& j, uint16_t w, uint16_t h) {
  for (size_t i = 2; i + 9 < j.size(); ++i)
    if (j[i] == 0xFF && j[i + 1] >= 0xC0 && j[i + 1] <= 0xC3) {
      j[i + 5] = h >> 8, j[i + 6] = h & 0xFF, j[i + 7] = w >> 8, j[i + 8] = w & 0xFF;
      return;
    }
}

}  // namespace

const std::vector<std::string>& BadImageCaseNames() {
  static const std::vector<std::string> n = {"not_jpeg", "truncated", "huge_header",
                                             "corrupt_middle"};
  return n;
}

const std::vector<std::string>& BadTracksCaseNames() {
  static const std::vector<std::string> n = {"nan_position", "inf_velocity", "huge_position",
                                             "too_many_agents"};
  return n;
}

std::optional<BadImageCase> ParseBadImageCase(const std::string& name) {
  return ByName<BadImageCase>(BadImageCaseNames(), name);
}

std::optional<BadTracksCase> ParseBadTracksCase(const std::string& name) {
  return ByName<BadTracksCase>(BadTracksCaseNames(), name);
}

void MakeBadJpeg(BadImageCase c, std::vector<uint8_t>& jpeg) {
  switch (c) {
    case BadImageCase::kNotJpeg:
      jpeg.assign(1024, 0x42);
      break;
    case BadImageCase::kTruncated:
      jpeg.resize(jpeg.size() / 2);
      break;
    case BadImageCase::kHugeHeader:
      ClaimFrameSize(jpeg, 30000, 30000);
      break;
    case BadImageCase::kCorruptMiddle: {
      // 0x55 never forms a marker (0xFF), so the file still parses as a JPEG.
      const size_t from = jpeg.size() / 2, to = std::min(jpeg.size(), from + 256);
      std::fill(jpeg.begin() + static_cast<std::ptrdiff_t>(from),
                jpeg.begin() + static_cast<std::ptrdiff_t>(to), 0x55);
      break;
    }
  }
}

void MakeBadTracks(BadTracksCase c, TrackedObjects& tracks) {
  if (tracks.agents.empty()) tracks.agents.push_back(AgentState{});
  switch (c) {
    case BadTracksCase::kNanPosition:
      for (auto& a : tracks.agents) a.x_m = std::numeric_limits<double>::quiet_NaN();
      break;
    case BadTracksCase::kInfVelocity:
      for (auto& a : tracks.agents) a.vx_mps = std::numeric_limits<double>::infinity();
      break;
    case BadTracksCase::kHugePosition:
      for (auto& a : tracks.agents) a.x_m = 1e300;
      break;
    case BadTracksCase::kTooManyAgents: {
      const AgentState first = tracks.agents.front();
      tracks.agents.resize(1100, first);
      for (size_t i = 0; i < tracks.agents.size(); ++i)
        tracks.agents[i].id = static_cast<uint32_t>(100000 + i);
      break;
    }
  }
}

}  // namespace mapunc
