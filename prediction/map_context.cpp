#include "prediction/map_context.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mapunc::prediction {
namespace {

constexpr int kMaxRasterCells = 400 * 400;

bool FiniteVertex(const MapVertex& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.b_x) && std::isfinite(v.b_y) &&
         v.b_x >= 0.0 && v.b_y >= 0.0;
}

}  // namespace

void PrepareSegment(BoundarySegment* s) {
  const Eigen::Vector2d d = s->b - s->a;
  s->length = d.norm();
  s->unit = s->length > 0.0 ? Eigen::Vector2d(d / s->length) : Eigen::Vector2d(1.0, 0.0);
  const double nx = -s->unit.y(), ny = s->unit.x();
  s->var_n_a = s->ca.Along(nx, ny);
  s->var_n_b = s->cb.Along(nx, ny);
}

Lane MakeLane(std::vector<UncertainPoint> pts, uint32_t id, double confidence, bool derived) {
  Lane l;
  l.element_id = id;
  l.confidence = confidence;
  l.derived = derived;
  // Drop repeated points so every segment has a direction.
  for (auto& p : pts)
    if (l.pts.empty() || (p.p - l.pts.back().p).norm() > 1e-3) l.pts.push_back(p);
  l.s.resize(l.pts.size());
  l.lo = l.hi = l.pts.empty() ? Eigen::Vector2d::Zero() : l.pts[0].p;
  for (size_t k = 0; k < l.pts.size(); ++k) {
    l.s[k] = k == 0 ? 0.0 : l.s[k - 1] + (l.pts[k].p - l.pts[k - 1].p).norm();
    l.lo = l.lo.cwiseMin(l.pts[k].p);
    l.hi = l.hi.cwiseMax(l.pts[k].p);
  }
  return l;
}

MapContext MapContext::Build(const VectorMap& map, const PredictorOptions& options) {
  MapContext ctx;
  ctx.stamp_ns_ = map.stamp_ns;
  ctx.has_map_ = true;
  const Pose2& ego = map.ego_pose;
  // Mapper (ego) frame -> global frame is a rotation by the map's ego yaw.
  const double c = std::cos(ego.yaw), s = std::sin(ego.yaw);
  std::vector<Lane> centerlines, markings;
  int boundary_elements = 0;
  for (const MapElement& e : map.elements) {
    ++ctx.counters_.elements;
    if (!std::all_of(e.vertices.begin(), e.vertices.end(), FiniteVertex) ||
        !std::isfinite(e.score)) {
      ++ctx.counters_.rejected_non_finite;
      continue;
    }
    std::vector<UncertainPoint> pts;
    pts.reserve(e.vertices.size() + 1);
    for (const MapVertex& v : e.vertices) {
      UncertainPoint u;
      u.p = {ego.x + c * v.x - s * v.y, ego.y + s * v.x + c * v.y};
      if (options.use_map_uncertainty)
        u.cov = Cov2::FromLaplaceScales(v.b_x, v.b_y).Rotated(ego.yaw);
      pts.push_back(u);
    }
    if (e.closed && !pts.empty()) pts.push_back(pts.front());
    const MapClass label = e.Label();
    const double conf = std::clamp(e.score, 0.0, 1.0) * e.class_probs[static_cast<int>(label)];
    Lane line = MakeLane(std::move(pts), e.id, conf, false);
    if (line.pts.size() < 2) {
      ++ctx.counters_.degenerate;
      continue;
    }
    switch (label) {
      case MapClass::kCenterline:
        centerlines.push_back(std::move(line));
        break;
      case MapClass::kBoundary:
        ++boundary_elements;
        for (size_t k = 0; k + 1 < line.pts.size(); ++k) {
          BoundarySegment sg;
          sg.a = line.pts[k].p;
          sg.b = line.pts[k + 1].p;
          sg.ca = line.pts[k].cov;
          sg.cb = line.pts[k + 1].cov;
          sg.confidence = conf;
          sg.element = boundary_elements - 1;
          PrepareSegment(&sg);
          ctx.segments_.push_back(sg);
        }
        markings.push_back(std::move(line));
        break;
      case MapClass::kDivider:
        markings.push_back(std::move(line));
        break;
      case MapClass::kPedCrossing:
        break;  // crossings neither guide nor block vehicles
    }
  }
  if (centerlines.empty() && !markings.empty()) {
    centerlines = DeriveCenterlines(markings, 2.4, 5.0);
    ctx.counters_.derived_centerlines = static_cast<int>(centerlines.size());
  }
  ctx.lanes_ = std::move(centerlines);
  ctx.LinkLanes(options.lane_connect_distance_m);
  ctx.BuildRaster();
  return ctx;
}

void MapContext::LinkLanes(double connect_distance_m) {
  for (size_t i = 0; i < lanes_.size(); ++i) {
    Lane& a = lanes_[i];
    const size_t n = a.pts.size();
    const Eigen::Vector2d end = a.pts[n - 1].p;
    const Eigen::Vector2d dir_a = (a.pts[n - 1].p - a.pts[n - 2].p).normalized();
    for (size_t j = 0; j < lanes_.size(); ++j) {
      if (j == i) continue;
      const Lane& b = lanes_[j];
      if ((b.pts[0].p - end).norm() > connect_distance_m) continue;
      const Eigen::Vector2d dir_b = (b.pts[1].p - b.pts[0].p).normalized();
      if (dir_a.dot(dir_b) < 0.3) continue;  // not a continuation (> ~72 degrees)
      if (b.derived && a.derived && b.element_id == a.element_id) continue;
      a.successors.push_back(static_cast<int>(j));
    }
  }
}

void MapContext::BuildRaster() {
  if (segments_.empty()) return;
  Eigen::Vector2d lo = segments_[0].a, hi = segments_[0].a;
  for (const auto& sg : segments_) {
    lo = lo.cwiseMin(sg.a).cwiseMin(sg.b);
    hi = hi.cwiseMax(sg.a).cwiseMax(sg.b);
  }
  lo.array() -= kNearReachM + 1.0;
  hi.array() += kNearReachM + 1.0;
  cell_m_ = 1.0;
  while (((hi.x() - lo.x()) / cell_m_) * ((hi.y() - lo.y()) / cell_m_) > kMaxRasterCells)
    cell_m_ *= 2.0;
  origin_ = lo;
  nx_ = static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_m_));
  ny_ = static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_m_));
  const size_t n_cells = static_cast<size_t>(nx_) * ny_;
  cells_.assign(n_cells, Cell{});
  std::vector<double> nearest_d2(n_cells, 1e36);
  // (cell, segment) for every segment close to a cell, gathered in segment order and then
  // grouped by cell with a stable counting sort into one flat list: each cell's list is in
  // index order, and a copy of the context needs no pointer fixed.
  std::vector<std::pair<int, int>> close_pairs;
  const double half_diag = cell_m_ * 0.7072;
  const double near_reach = kNearReachM + half_diag, close_reach = kCloseReachM + half_diag;
  const double near_reach2 = near_reach * near_reach, close_reach2 = close_reach * close_reach;
  for (size_t i = 0; i < segments_.size(); ++i) {
    const auto& sg = segments_[i];
    const Eigen::Vector2d slo = sg.a.cwiseMin(sg.b).array() - near_reach;
    const Eigen::Vector2d shi = sg.a.cwiseMax(sg.b).array() + near_reach;
    const int x0 = std::max(0, int((slo.x() - origin_.x()) / cell_m_));
    const int x1 = std::min(nx_ - 1, int((shi.x() - origin_.x()) / cell_m_));
    const int y0 = std::max(0, int((slo.y() - origin_.y()) / cell_m_));
    const int y1 = std::min(ny_ - 1, int((shi.y() - origin_.y()) / cell_m_));
    // Squared distances, with the segment's precomputed direction: this loop is most of
    // the map preparation.
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const Eigen::Vector2d ac = origin_ + cell_m_ * Eigen::Vector2d(ix + 0.5, iy + 0.5) - sg.a;
        const double along = std::clamp(ac.dot(sg.unit), 0.0, sg.length);
        const double d2 = (ac - along * sg.unit).squaredNorm();
        const int c = iy * nx_ + ix;
        if (d2 <= close_reach2) close_pairs.emplace_back(c, static_cast<int>(i));
        if (d2 <= near_reach2 && d2 < nearest_d2[c]) {
          nearest_d2[c] = d2;
          cells_[c].nearest = static_cast<int>(i);
        }
      }
  }
  std::vector<int> first(n_cells + 1, 0);
  for (const auto& [c, i] : close_pairs) ++first[c + 1];
  for (size_t c = 0; c < n_cells; ++c) first[c + 1] += first[c];
  close_.resize(close_pairs.size());
  std::vector<int> fill(first.begin(), first.end() - 1);
  for (const auto& [c, i] : close_pairs) close_[fill[c]++] = i;
  for (size_t c = 0; c < n_cells; ++c) {
    cells_[c].close_first = first[c];
    cells_[c].close_last = first[c + 1];
  }
}

const MapContext::Cell* MapContext::CellAt(const Eigen::Vector2d& p) const {
  if (cells_.empty() || !std::isfinite(p.x()) || !std::isfinite(p.y())) return nullptr;
  const double fx = (p.x() - origin_.x()) / cell_m_, fy = (p.y() - origin_.y()) / cell_m_;
  if (fx < 0.0 || fy < 0.0 || fx >= nx_ || fy >= ny_) return nullptr;
  return &cells_[size_t(int(fy)) * nx_ + int(fx)];
}

}  // namespace mapunc::prediction
