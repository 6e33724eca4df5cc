// The BEV grid over the perception range, in the ego frame (x forward, y left).
// Row 0 is the front edge (x = +range_x/2), column 0 the left edge
// (y = +range_y/2), so the grid reads like a top view with forward up.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace mapunc::mapping {

struct BevGrid {
  double cell_m = 0.15;
  double range_x_m = 60.0;
  double range_y_m = 30.0;
  int rows = 400;  // along x
  int cols = 200;  // along y

  static BevGrid Make(double range_x_m, double range_y_m, double cell_m) {
    BevGrid g;
    g.cell_m = cell_m;
    g.range_x_m = range_x_m;
    g.range_y_m = range_y_m;
    g.rows = static_cast<int>(std::lround(range_x_m / cell_m));
    g.cols = static_cast<int>(std::lround(range_y_m / cell_m));
    return g;
  }
  int size() const { return rows * cols; }
  /// Ego-frame centre of a cell.
  Eigen::Vector2d CellCentre(int r, int c) const {
    return {range_x_m / 2.0 - (r + 0.5) * cell_m, range_y_m / 2.0 - (c + 0.5) * cell_m};
  }
  /// Continuous (row, col) of an ego point; cell (r, c) spans [r, r+1) x [c, c+1).
  Eigen::Vector2d ToGrid(const Eigen::Vector2d& p) const {
    return {(range_x_m / 2.0 - p.x()) / cell_m, (range_y_m / 2.0 - p.y()) / cell_m};
  }
  /// Ego point of a continuous grid position (row, col).
  Eigen::Vector2d FromGrid(double r, double c) const {
    return {range_x_m / 2.0 - r * cell_m, range_y_m / 2.0 - c * cell_m};
  }
  bool Contains(const Eigen::Vector2d& p) const {
    return std::abs(p.x()) <= range_x_m / 2.0 && std::abs(p.y()) <= range_y_m / 2.0;
  }
};

}  // namespace mapunc::mapping
