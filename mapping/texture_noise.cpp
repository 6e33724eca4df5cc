#include "mapping/texture_noise.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace mapunc::mapping {

cv::Mat TextureNoise(const cv::Mat& tophat, const cv::Mat& observed, double threshold,
                     double window_cells) {
  // Not the markings, nor their blurred edges (two cells around them).
  cv::Mat marks = tophat >= threshold;
  cv::dilate(marks, marks, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  const cv::Mat ground = (marks == 0) & (observed > 0);
  cv::Mat values, weights;
  tophat.convertTo(values, CV_32F);
  ground.convertTo(weights, CV_32F, 1.0 / 255.0);
  values = values.mul(weights);
  const double total_weight = cv::sum(weights)[0];
  const cv::Mat none(tophat.size(), CV_32F, cv::Scalar(0));
  if (total_weight <= 0.0) return none;
  const double global_mean = cv::sum(values)[0] / total_weight;
  if (global_mean <= 0.0) return none;
  const int k = std::max(3, static_cast<int>(window_cells) | 1);
  cv::Mat local_sum, local_weight, ratio;
  cv::boxFilter(values, local_sum, CV_32F, cv::Size(k, k), cv::Point(-1, -1), false);
  cv::boxFilter(weights, local_weight, CV_32F, cv::Size(k, k), cv::Point(-1, -1), false);
  cv::divide(local_sum, local_weight, ratio, 1.0 / global_mean);
  ratio.setTo(0.0f, local_weight <= 0.5f);  // no ground cell in the window
  return ratio;
}

double MeanAlong(const cv::Mat& field, const std::vector<Eigen::Vector2d>& line,
                 const BevGrid& grid) {
  double sum = 0.0;
  int n = 0;
  for (const Eigen::Vector2d& p : line) {
    const Eigen::Vector2d rc = grid.ToGrid(p);
    const int r = static_cast<int>(rc.x()), c = static_cast<int>(rc.y());
    if (r < 0 || c < 0 || r >= field.rows || c >= field.cols) continue;
    sum += field.at<float>(r, c);
    ++n;
  }
  return n > 0 ? sum / n : 1.0;
}

}  // namespace mapunc::mapping
