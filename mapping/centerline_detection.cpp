#include "mapping/centerline_detection.hpp"

namespace mapunc::mapping {

std::vector<RawElement> FindCenterlines(const std::vector<RawElement>& lines) {
  std::vector<RawElement> out;
  for (size_t a = 0; a < lines.size(); ++a) {
    for (size_t b = a + 1; b < lines.size(); ++b) {
      const auto& la = lines[a].line;
      const auto& lb = lines[b].line;
      if (la.size() < 2 || lb.size() < 2) continue;
      std::vector<Eigen::Vector2d> mid;
      std::vector<double> gaps;
      for (size_t i = 0; i < la.size(); ++i) {
        double best = 1e9;
        size_t bj = 0;
        for (size_t j = 0; j < lb.size(); ++j) {
          const double d = (la[i] - lb[j]).norm();
          if (d < best) best = d, bj = j;
        }
        if (best < 2.5 || best > 5.0 || bj == 0 || bj + 1 == lb.size()) continue;
        mid.push_back(0.5 * (la[i] + lb[bj]));
        gaps.push_back(std::max(lines[a].gap_m[i], lines[b].gap_m[bj]));
      }
      if (mid.size() < 8) continue;
      RawElement e;
      e.cls = MapClass::kCenterline;
      e.line = mid;
      e.gap_m = gaps;
      e.spread_m = 0.5 * (lines[a].spread_m + lines[b].spread_m);
      e.contrast = std::min(lines[a].contrast, lines[b].contrast);
      e.snr = std::min(lines[a].snr, lines[b].snr);
      e.quality = 0.8 * std::min(lines[a].quality, lines[b].quality);
      out.push_back(std::move(e));
    }
  }
  return out;
}
}  // namespace mapunc::mapping
