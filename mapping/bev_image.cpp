#include "mapping/bev_image.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {

cv::Mat DecodeToWorkingScale(const std::vector<uint8_t>& jpeg, const cv::Mat& decoded,
                             int calib_width, int calib_height, int reduction,
                             std::string* error) {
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
      int flag = cv::IMREAD_GRAYSCALE;
      if (reduction == 2) flag = cv::IMREAD_REDUCED_GRAYSCALE_2;
      if (reduction == 4) flag = cv::IMREAD_REDUCED_GRAYSCALE_4;
      if (reduction == 8) flag = cv::IMREAD_REDUCED_GRAYSCALE_8;
      const cv::Mat buf(1, static_cast<int>(jpeg.size()), CV_8UC1,
                        const_cast<uint8_t*>(jpeg.data()));
      gray = cv::imdecode(buf, flag);
      if (gray.empty()) {
        *error = "JPEG could not be decoded";
        return {};
      }
      if (gray.cols != w || gray.rows != h) {
        *error = "decoded JPEG is " + std::to_string(gray.cols) + "x" +
                 std::to_string(gray.rows) + " at 1/" + std::to_string(reduction) +
                 ", expected " + std::to_string(w) + "x" + std::to_string(h);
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

BevImage SampleBev(const GroundLookup& lookup, const std::vector<cv::Mat>& images) {
  const BevGrid& grid = lookup.grid();
  BevImage bev;
  bev.gray = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
  bev.observed = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
  bev.camera = cv::Mat(grid.rows, grid.cols, CV_8SC1, cv::Scalar(-1));
  const int n = static_cast<int>(images.size());
  auto available = [&](const CellView& v) {
    return v.camera >= 0 && v.camera < n && !images[v.camera].empty();
  };
  const auto& cells = lookup.cells();
  uint8_t* g = bev.gray.ptr<uint8_t>();
  uint8_t* o = bev.observed.ptr<uint8_t>();
  int8_t* cam = bev.camera.ptr<int8_t>();
  int seen = 0;
  for (int i = 0; i < grid.size(); ++i) {
    const CellGeometry& c = cells[i];
    const bool a = available(c.best), b = available(c.second) && c.second.weight > 0.0f;
    if (a && b) {
      const float v = c.best.weight * images[c.best.camera].data[c.best.pixel] +
                      c.second.weight * images[c.second.camera].data[c.second.pixel];
      g[i] = static_cast<uint8_t>(v + 0.5f);
      cam[i] = c.best.camera;
    } else if (a) {
      g[i] = images[c.best.camera].data[c.best.pixel];
      cam[i] = c.best.camera;
    } else if (b) {
      g[i] = images[c.second.camera].data[c.second.pixel];
      cam[i] = c.second.camera;
    } else {
      continue;
    }
    o[i] = 255;
    ++seen;
  }
  bev.observed_fraction = grid.size() > 0 ? static_cast<double>(seen) / grid.size() : 0.0;
  return bev;
}

}  // namespace mapunc::mapping
