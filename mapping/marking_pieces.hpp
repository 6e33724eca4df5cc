// Marking evidence on the BEV: connected pieces of bright cells (top-hat
// above a threshold), each described by its principal axes; and the small
// shared helpers of the detectors that group them.
#pragma once

#include <Eigen/Core>
#include <numeric>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/bev_grid.hpp"

namespace mapunc::mapping {

// A connected blob of marking evidence, described by its principal axes.
struct Piece {
  std::vector<Eigen::Vector2d> pts;  // cell centres, ego metres
  std::vector<float> contrast;       // top-hat value per cell
  Eigen::Vector2d centre{0, 0};
  Eigen::Vector2d u{1, 0};    // major axis (x component >= 0)
  Eigen::Vector2d v{0, 1};    // minor axis
  double tmin = 0, tmax = 0;  // extent along u about centre
  double length = 0, width = 0;
  double mean_contrast = 0;
  bool in_crossing = false;
};

struct UnionFind {
  std::vector<int> p;
  explicit UnionFind(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int Find(int a) { return p[a] == a ? a : p[a] = Find(p[a]); }
  void Unite(int a, int b) { p[Find(a)] = Find(b); }
};

/// Fills a piece's centre, axes, extent, length, width and mean contrast from its points.
void DescribePiece(Piece* pc, double cell);

/// Pieces of marking evidence: top-hat above threshold, connected (at least 3 cells).
std::vector<Piece> FindPieces(const cv::Mat& tophat, const cv::Mat& observed, double threshold,
                              const BevGrid& grid);

/// How much brighter a piece is than the ground on its darker side: per cell,
/// the gray at the cell minus the gray `side_m` beyond the piece's edge on
/// either side of its axis (medians per side, the smaller returned). `gray`
/// must hold a value in every cell (unseen ones filled).
double SideContrast(const Piece& piece, const cv::Mat& gray, const BevGrid& grid, double side_m);

/// Median (upper median for an even count); 0 for none.
double Median(std::vector<double> v);

/// Angle between two axes (undirected), radians in [0, pi/2].
double AngleBetweenAxes(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

}  // namespace mapunc::mapping
