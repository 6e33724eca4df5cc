// The road term of a path, integrated over the boundaries' uncertainty: every boundary
// element the path comes near is followed on its own. Its true line lies at a
// Laplace-distributed distance from its mean (scale b along the normal, plus the floor)
// and it exists with probability c. The path is blocked by it once it has gone past the
// true line, so
//   P(not blocked up to station k) = 1 - c + c F(d_min; b),
// d_min = the smallest signed distance to the mean line so far (negative once crossed, by
// crossing parity). The agent is on the road now, so each term is conditioned on the
// start: divided by the same expression at the start position (an element not near the
// start has 1 there). A boundary the mapper put under the agent therefore blocks the
// paths that go further out by exp(-excess / b) rather than outright, and an unsure one
// (large b) less.
#include <algorithm>
#include <cmath>

#include "prediction/candidate_paths.hpp"

namespace mapunc::prediction {
namespace {

constexpr int kMaxTracked = 16;  // boundary elements followed along one path; more are ignored

bool SegmentsCross(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& b) {
  const Eigen::Vector2d r = q - p, s = b - a;
  const double den = r.x() * s.y() - r.y() * s.x();
  if (std::abs(den) < 1e-12) return false;
  const Eigen::Vector2d ap = a - p;
  const double t = (ap.x() * s.y() - ap.y() * s.x()) / den;  // along the path step
  const double u = (ap.x() * r.y() - ap.y() * r.x()) / den;  // along the boundary
  // Half-open on both so a crossing through a shared vertex counts once.
  return t > 0.0 && t <= 1.0 && u >= 0.0 && u < 1.0;
}

double Keep(double d, double b, double c) { return 1.0 - c + c * LaplaceCdf(d, b); }

// One boundary element followed along the path.
struct Tracked {
  int element;
  bool crossed;       // odd number of crossings so far
  int cross_seg;      // the segment crossed last (distance once out of reach)
  double d_min;       // running minimum of the signed distance (m)
  double b;           // Laplace scale at that point
  double confidence;  // c
  double keep_start;  // 1 - c + c F(d0; b0) at the start, 1 if not near it
  double ratio;       // min(1, (1 - c + c F(d_min; b)) / keep_start)
};

// The nearest boundary segment of a cell (among the close ones, and the cell's nearest).
struct Near {
  int seg = -1;
  double d2 = 1e18, w = 0.0;
};

class RoadScorer {
 public:
  // tracked_ is left uninitialised: only its first n_ entries are ever read, each written
  // by Find first, and one scorer is made per path.
  // cppcheck-suppress uninitMemberVar
  RoadScorer(const MapContext& map, const PredictorOptions& o)
      : map_(map), segs_(map.segments()), o_(o) {}

  /// Every element near the agent's start: the evidence that it is on the road.
  void Start(const Eigen::Vector2d& g, const MapContext::Cell* cell) {
    if (cell) {
      for (int i : map_.CloseTo(*cell)) StartOn(i, g);
      if (cell->nearest >= 0) StartOn(cell->nearest, g);
    }
    for (int t = 0; t < n_; ++t) {
      tracked_[t].keep_start =
          std::max(1e-300, Keep(tracked_[t].d_min, tracked_[t].b, tracked_[t].confidence));
      tracked_[t].ratio = 1.0;
    }
  }

  /// One step of the path from `prev` to `g`: P(still on the road) at g.
  double Step(const Eigen::Vector2d& prev, const MapContext::Cell* prev_cell,
              const Eigen::Vector2d& g, const MapContext::Cell* cell) {
    // Crossings: a segment crossed by this step passes within half a step of one of its
    // ends, so it is in the close list of one of the two cells.
    const MapContext::SegmentRange close = cell ? map_.CloseTo(*cell) : MapContext::SegmentRange{};
    for (int i : close) TestCrossing(i, prev, g);
    if (prev_cell && prev_cell != cell)
      for (int i : map_.CloseTo(*prev_cell))
        if (std::find(close.begin(), close.end(), i) == close.end()) TestCrossing(i, prev, g);
    // The nearest boundary is followed exactly; elements crossed before, by their distance
    // to the segment crossed (a farther, uncrossed one matters less than the nearest and is
    // picked up when it becomes the nearest).
    const Near nb = Nearest(cell, g);
    int nearest_element = -1;
    if (nb.seg >= 0) {
      Tracked* t = Find(segs_[nb.seg].element);
      if (t) {
        nearest_element = t->element;
        if (t->crossed || t->d_min < 0.0 || nb.d2 < t->d_min * t->d_min) {
          const double dist = std::sqrt(nb.d2);
          Update(t, t->crossed ? -dist : dist, nb.seg, nb.w);
        }
      }
    }
    double p = 1.0;
    for (int t = 0; t < n_; ++t) {
      Tracked& tr = tracked_[t];
      if (tr.crossed && tr.cross_seg >= 0 && tr.element != nearest_element) {
        double w = 0.0;
        Update(&tr, -std::sqrt(Distance2(tr.cross_seg, g, &w)), tr.cross_seg, w);
      }
      p *= tr.ratio;
    }
    return p;
  }

 private:
  Tracked* Find(int element) {
    for (int t = 0; t < n_; ++t)
      if (tracked_[t].element == element) return &tracked_[t];
    if (n_ == kMaxTracked) return nullptr;
    tracked_[n_] = {element, false, -1, 1e18, 1.0, 1.0, 1.0, 1.0};
    return &tracked_[n_++];
  }
  double ScaleAt(int i, double w) const {
    const BoundarySegment& sg = segs_[i];
    const double var = (1.0 - w) * sg.var_n_a + w * sg.var_n_b;
    return LaplaceScaleOfSigma(std::sqrt(std::max(0.0, var))) + o_.boundary_floor_b_m;
  }
  double Distance2(int i, const Eigen::Vector2d& g, double* w) const {
    const BoundarySegment& sg = segs_[i];
    const Eigen::Vector2d ag = g - sg.a;
    const double along = std::clamp(ag.dot(sg.unit), 0.0, sg.length);
    *w = sg.length > 0.0 ? along / sg.length : 0.0;
    return (ag - along * sg.unit).squaredNorm();
  }
  Near Nearest(const MapContext::Cell* cell, const Eigen::Vector2d& g) const {
    Near best;
    if (!cell) return best;
    double w = 0.0;
    for (int i : map_.CloseTo(*cell)) {
      const double d2 = Distance2(i, g, &w);
      if (d2 < best.d2) best = {i, d2, w};
    }
    if (best.seg < 0 && cell->nearest >= 0) {
      best.d2 = Distance2(cell->nearest, g, &best.w);
      best.seg = cell->nearest;
    }
    return best;
  }
  void Update(Tracked* t, double d, int seg, double w) const {
    if (d >= t->d_min) return;
    t->d_min = d;
    t->b = ScaleAt(seg, w);
    t->confidence = segs_[seg].confidence;
    // Far on the agent's side (F > 1 - 1e-4): nothing to pay, no need to evaluate.
    t->ratio = d > 9.0 * t->b ? 1.0 : std::min(1.0, Keep(d, t->b, t->confidence) / t->keep_start);
  }
  void StartOn(int i, const Eigen::Vector2d& g) {
    double w = 0.0;
    Tracked* t = Find(segs_[i].element);
    if (t) Update(t, std::sqrt(Distance2(i, g, &w)), i, w);
  }
  void TestCrossing(int i, const Eigen::Vector2d& prev, const Eigen::Vector2d& g) {
    const BoundarySegment& sg = segs_[i];
    const Eigen::Vector2d ag = g - sg.a, ap = prev - sg.a;
    const double side_g = sg.unit.x() * ag.y() - sg.unit.y() * ag.x();
    const double side_p = sg.unit.x() * ap.y() - sg.unit.y() * ap.x();
    if ((side_g > 0.0) != (side_p > 0.0) && SegmentsCross(prev, g, sg.a, sg.b)) {
      Tracked* t = Find(sg.element);
      if (!t) return;
      t->crossed = !t->crossed;
      t->cross_seg = i;
    }
  }

  const MapContext& map_;
  const std::vector<BoundarySegment>& segs_;
  const PredictorOptions& o_;
  Tracked tracked_[kMaxTracked];
  int n_ = 0;
};

}  // namespace

void ScoreRoad(const AgentFrame& frame, const MapContext& map, const PredictorOptions& o,
               CandidatePath* path) {
  if (map.segments().empty() || path->st.empty()) return;
  RoadScorer scorer(map, o);
  Eigen::Vector2d prev = frame.ToGlobal(path->st[0].p);
  const MapContext::Cell* prev_cell = map.CellAt(prev);
  scorer.Start(prev, prev_cell);
  path->st[0].log_road = 0.0;
  double log_min = 0.0;
  for (size_t k = 1; k < path->st.size(); ++k) {
    const Eigen::Vector2d g = frame.ToGlobal(path->st[k].p);
    const MapContext::Cell* cell = map.CellAt(g);
    const double p = scorer.Step(prev, prev_cell, g, cell);
    if (p < 1.0) log_min = std::min(log_min, std::log(std::max(p, o.road_probability_floor)));
    path->st[k].log_road = log_min;
    if (p <= o.road_probability_floor) {
      // At the floor: the running minimum cannot change any more.
      for (size_t j = k + 1; j < path->st.size(); ++j) path->st[j].log_road = log_min;
      return;
    }
    prev = g;
    prev_cell = cell;
  }
}

}  // namespace mapunc::prediction
