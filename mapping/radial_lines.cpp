#include "mapping/radial_lines.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace mapunc::mapping {
namespace {

struct LineFit {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d dir = Eigen::Vector2d::UnitX();
};

LineFit Fit(const std::vector<Eigen::Vector2d>& line) {
  LineFit f;
  if (line.empty()) return f;
  for (const auto& p : line) f.centre += p;
  f.centre /= static_cast<double>(line.size());
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  for (const auto& p : line) c += (p - f.centre) * (p - f.centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  f.dir = es.eigenvectors().col(1);
  return f;
}

double DistanceToLine(const LineFit& f, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - f.centre;
  return std::abs(f.dir.x() * d.y() - f.dir.y() * d.x());
}

}  // namespace

bool PointsAtRig(const std::vector<Eigen::Vector2d>& line, double radius_m, double rig_length_m,
                 double max_bend_m) {
  if (line.size() < 2) return false;
  const LineFit f = Fit(line);
  for (const auto& p : line)
    if (DistanceToLine(f, p) > max_bend_m) return false;  // curved: no viewing ray
  // The distance from the rig segment to the infinite line: the smaller of its ends'
  // unless the line crosses the segment.
  const Eigen::Vector2d a(0.0, 0.0), b(rig_length_m, 0.0);
  const auto side = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - f.centre;
    return f.dir.x() * d.y() - f.dir.y() * d.x();
  };
  if ((side(a) > 0.0) != (side(b) > 0.0)) return true;
  return std::min(DistanceToLine(f, a), DistanceToLine(f, b)) < radius_m;
}

double AngleToHeading(const std::vector<Eigen::Vector2d>& line) {
  const LineFit f = Fit(line);
  return std::atan2(std::abs(f.dir.y()), std::abs(f.dir.x()));
}

}  // namespace mapunc::mapping
