#include "mapping/marking_pieces.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {

void DescribePiece(Piece* pc, double cell) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pc->pts) c += p;
  c /= static_cast<double>(pc->pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pc->pts) cov += (p - c) * (p - c).transpose();
  cov /= static_cast<double>(pc->pts.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  Eigen::Vector2d u = es.eigenvectors().col(1);
  if (u.x() < 0 || (std::abs(u.x()) < 1e-9 && u.y() < 0)) u = -u;
  pc->centre = c;
  pc->u = u;
  pc->v = Eigen::Vector2d(-u.y(), u.x());
  pc->tmin = 1e9, pc->tmax = -1e9;
  for (const auto& p : pc->pts) {
    const double t = (p - c).dot(u);
    pc->tmin = std::min(pc->tmin, t);
    pc->tmax = std::max(pc->tmax, t);
  }
  pc->length = pc->tmax - pc->tmin + cell;
  pc->width = pc->pts.size() * cell * cell / pc->length;
  double s = 0;
  for (float k : pc->contrast) s += k;
  pc->mean_contrast = s / std::max<size_t>(1, pc->contrast.size());
}

double SideContrast(const Piece& piece, const cv::Mat& gray, const BevGrid& grid, double side_m) {
  const double reach = 0.5 * piece.width + side_m;
  auto at = [&](const Eigen::Vector2d& p, double* v) {
    const Eigen::Vector2d g = grid.ToGrid(p);
    const int r = static_cast<int>(g.x()), c = static_cast<int>(g.y());
    if (r < 0 || c < 0 || r >= grid.rows || c >= grid.cols) return false;
    *v = gray.at<uint8_t>(r, c);
    return true;
  };
  std::vector<double> left, right;
  const size_t step = std::max<size_t>(1, piece.pts.size() / 40);
  for (size_t k = 0; k < piece.pts.size(); k += step) {
    const Eigen::Vector2d& p = piece.pts[k];
    const Eigen::Vector2d on_axis = p - (p - piece.centre).dot(piece.v) * piece.v;
    double v0, vl, vr;
    if (!at(p, &v0)) continue;
    if (at(on_axis + reach * piece.v, &vl)) left.push_back(v0 - vl);
    if (at(on_axis - reach * piece.v, &vr)) right.push_back(v0 - vr);
  }
  if (left.empty() || right.empty()) return 0.0;
  return std::min(Median(left), Median(right));
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  return v[m];
}

double AngleBetweenAxes(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::min(1.0, std::abs(a.dot(b))));
}

std::vector<Piece> FindPieces(const cv::Mat& tophat, const cv::Mat& observed, double threshold,
                              const BevGrid& grid) {
  cv::Mat mask = (tophat > threshold) & observed;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Piece> pieces(std::max(0, n - 1));
  for (int r = 0; r < labels.rows; ++r) {
    const int* lr = labels.ptr<int>(r);
    const uint8_t* th = tophat.ptr<uint8_t>(r);
    for (int c = 0; c < labels.cols; ++c) {
      if (lr[c] <= 0) continue;
      Piece& p = pieces[lr[c] - 1];
      p.pts.push_back(grid.CellCentre(r, c));
      p.contrast.push_back(th[c]);
    }
  }
  std::vector<Piece> out;
  for (auto& p : pieces) {
    if (p.pts.size() < 3) continue;
    DescribePiece(&p, grid.cell_m);
    out.push_back(std::move(p));
  }
  return out;
}
}  // namespace mapunc::mapping
