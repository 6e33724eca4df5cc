#include "mapping/bev_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mapping/body_registration.hpp"
#include "mapping/jpeg_decoder.hpp"

namespace mapunc::mapping {

cv::Mat DecodeToWorkingScale(const std::vector<uint8_t>& jpeg, const cv::Mat& decoded,
                             int calib_width, int calib_height, int reduction, std::string* error) {
  const int w = (calib_width + reduction - 1) / reduction;
  const int h = (calib_height + reduction - 1) / reduction;
  cv::Mat gray;
  try {
    if (!decoded.empty()) {
      cv::Mat g;
      if (decoded.channels() == 3) {
        cv::cvtColor(decoded, g, cv::COLOR_BGR2GRAY);
      } else if (decoded.channels() == 1) {
        g = decoded;
      } else {
        *error = "unsupported channel count " + std::to_string(decoded.channels());
        return {};
      }
      if (g.cols == w && g.rows == h) {
        gray = g;
      } else if (g.cols == calib_width && g.rows == calib_height) {
        cv::resize(g, gray, cv::Size(w, h), 0, 0, cv::INTER_AREA);
      } else {
        *error = "image is " + std::to_string(g.cols) + "x" + std::to_string(g.rows) +
                 ", calibration says " + std::to_string(calib_width) + "x" +
                 std::to_string(calib_height);
        return {};
      }
    } else {
      // A JPEG must start with SOI and end with EOI; a truncated file would
      // otherwise decode into a silently grey lower half.
      if (jpeg.size() < 4 || jpeg[0] != 0xFF || jpeg[1] != 0xD8) {
        *error = "not a JPEG (" + std::to_string(jpeg.size()) + " bytes)";
        return {};
      }
      size_t end = jpeg.size();
      while (end > 2 && jpeg[end - 1] == 0x00) --end;  // tolerate zero padding
      if (jpeg[end - 2] != 0xFF || jpeg[end - 1] != 0xD9) {
        *error = "truncated JPEG (no end-of-image marker)";
        return {};
      }
      gray = DecodeJpegGray(jpeg.data(), jpeg.size(), reduction, error);
      if (gray.empty()) return {};
      if (gray.cols != w || gray.rows != h) {
        *error = "decoded JPEG is " + std::to_string(gray.cols) + "x" + std::to_string(gray.rows) +
                 " at 1/" + std::to_string(reduction) + ", expected " + std::to_string(w) + "x" +
                 std::to_string(h);
        return {};
      }
    }
  } catch (const cv::Exception& e) {
    *error = std::string("OpenCV: ") + e.what();
    return {};
  }
  if (!gray.isContinuous()) gray = gray.clone();
  return gray;
}

BevImage SampleBev(const GroundLookup& lookup, const std::vector<cv::Mat>& images,
                   const std::vector<std::optional<Pose2>>& motion,
                   const std::vector<double>& gains, const std::vector<cv::Mat>& masks,
                   const std::vector<Eigen::Matrix3d>& warps) {
  const BevGrid& grid = lookup.grid();
  BevImage bev;
  bev.gray = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
  bev.observed = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
  bev.camera = cv::Mat(grid.rows, grid.cols, CV_8SC1, cv::Scalar(-1));
  const int n = static_cast<int>(images.size());
  // Per camera: does it need compensation (moved by more than a tenth of a cell)?
  // Its inverse motion as a rotation and a shift (Pose2::ToParent without a cos and a sin
  // per cell: they are the same for every cell a camera sees).
  struct Compensation {
    double x = 0.0, y = 0.0, cos_yaw = 1.0, sin_yaw = 0.0;
  };
  std::vector<char> moved(n, 0);
  std::vector<Compensation> inv(n);
  for (int i = 0; i < n && i < static_cast<int>(motion.size()); ++i) {
    if (!motion[i]) continue;
    const Pose2& m = *motion[i];
    const double reach = std::hypot(grid.range_x_m, grid.range_y_m) / 2.0;
    if (std::hypot(m.x, m.y) + std::abs(m.yaw) * reach > 0.1 * grid.cell_m) {
      moved[i] = 1;
      const Pose2 back = m.Inverse();
      inv[i] = {back.x, back.y, std::cos(back.yaw), std::sin(back.yaw)};
    }
  }
  // Brightness per camera through a table: the identity unless a gain is given.
  std::vector<std::array<uint8_t, 256>> lut(n);
  for (int i = 0; i < n; ++i) {
    const double gi = i < static_cast<int>(gains.size()) ? gains[i] : 1.0;
    for (int v = 0; v < 256; ++v)
      lut[i][v] = gi == 1.0 ? static_cast<uint8_t>(v)
                            : static_cast<uint8_t>(std::min<long>(255, std::lround(gi * v)));
  }
  const auto& cells = lookup.cells();
  // Per camera its object mask's pixels (nullptr: nothing masked); a mask of
  // another size than the camera's working-scale image is not used.
  std::vector<const uint8_t*> mask(n, nullptr);
  for (int i = 0; i < n && i < static_cast<int>(masks.size()); ++i)
    if (!masks[i].empty() && !images[i].empty() && masks[i].size == images[i].size &&
        masks[i].type() == CV_8UC1 && masks[i].isContinuous())
      mask[i] = masks[i].ptr<uint8_t>();
  // Pixel of camera `cam` for cell `idx` at (r, c); -1 when not seen.
  auto pixel = [&](const CellView& v, int idx, int r, int c) -> int32_t {
    if (v.camera < 0 || v.camera >= n || images[v.camera].empty()) return -1;
    int32_t p = v.pixel;
    if (moved[v.camera]) {
      const Compensation& k = inv[v.camera];
      const Eigen::Vector2d q = grid.CellCentre(r, c);
      const Eigen::Vector2d g(k.x + k.cos_yaw * q.x() - k.sin_yaw * q.y(),
                              k.y + k.sin_yaw * q.x() + k.cos_yaw * q.y());
      const Eigen::Vector2d rc = grid.ToGrid(g);
      const int rr = static_cast<int>(std::floor(rc.x())),
                cc = static_cast<int>(std::floor(rc.y()));
      if (rr < 0 || cc < 0 || rr >= grid.rows || cc >= grid.cols) return -1;
      p = lookup.PixelOf(v.camera, rr * grid.cols + cc);
    }
    if (p >= 0 && v.camera < static_cast<int>(warps.size())) {
      const cv::Mat& img = images[v.camera];
      p = WarpedPixel(warps[v.camera], p, img.cols, img.rows, lookup.reduction());
    }
    if (p >= 0 && mask[v.camera] && mask[v.camera][p]) return -1;
    return p;
  };
  uint8_t* g = bev.gray.ptr<uint8_t>();
  uint8_t* o = bev.observed.ptr<uint8_t>();
  int8_t* cam = bev.camera.ptr<int8_t>();
  int seen = 0;
  for (int r = 0, i = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.cols; ++c, ++i) {
      const CellGeometry& cell = cells[i];
      const int32_t pa = pixel(cell.best, i, r, c);
      const int32_t pb = cell.second.weight > 0.0f ? pixel(cell.second, i, r, c) : -1;
      if (pa >= 0 && pb >= 0) {
        const float v =
            cell.best.weight * lut[cell.best.camera][images[cell.best.camera].data[pa]] +
            cell.second.weight * lut[cell.second.camera][images[cell.second.camera].data[pb]];
        g[i] = static_cast<uint8_t>(v + 0.5f);
        cam[i] = cell.best.camera;
      } else if (pa >= 0) {
        g[i] = lut[cell.best.camera][images[cell.best.camera].data[pa]];
        cam[i] = cell.best.camera;
      } else if (pb >= 0) {
        g[i] = lut[cell.second.camera][images[cell.second.camera].data[pb]];
        cam[i] = cell.second.camera;
      } else {
        continue;
      }
      o[i] = 255;
      ++seen;
    }
  }
  bev.observed_fraction = grid.size() > 0 ? static_cast<double>(seen) / grid.size() : 0.0;
  return bev;
}

}  // namespace mapunc::mapping
