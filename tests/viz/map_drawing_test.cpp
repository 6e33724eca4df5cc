#include "viz/map_drawing.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace mapunc::viz {
namespace {

bool Near(const cv::Vec3b& px, const cv::Scalar& c, int tol = 40) {
  return std::abs(px[0] - c[0]) <= tol && std::abs(px[1] - c[1]) <= tol &&
         std::abs(px[2] - c[2]) <= tol;
}

MapElement Line(MapClass cls, std::vector<Eigen::Vector2d> pts, double b) {
  MapElement e;
  e.class_probs[static_cast<int>(cls)] = 1.0;
  e.score = 1.0;
  for (const auto& p : pts) e.vertices.push_back({p.x(), p.y(), b, b});
  return e;
}

TEST(BevCanvas, ForwardIsUpAndLeftIsLeft) {
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  EXPECT_EQ(canvas.image().cols, 300);
  EXPECT_EQ(canvas.image().rows, 600);
  const cv::Point2d centre = canvas.ToPixel({0, 0});
  EXPECT_DOUBLE_EQ(centre.x, 150);
  EXPECT_DOUBLE_EQ(centre.y, 300);
  EXPECT_LT(canvas.ToPixel({10, 0}).y, centre.y);  // ahead: up
  EXPECT_LT(canvas.ToPixel({0, 5}).x, centre.x);   // left: left
  EXPECT_DOUBLE_EQ(canvas.ToPixel({10, 5}).x, 100);
  EXPECT_DOUBLE_EQ(canvas.ToPixel({10, 5}).y, 200);
}

TEST(DrawMap, ClassColoursLandWhereTheElementsAre) {
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  MapStyle style;
  style.draw_ellipses = false;
  style.fade_by_confidence = false;
  DrawMap(canvas,
          {Line(MapClass::kBoundary, {{-20, -5}, {20, -5}}, 0.1),
           Line(MapClass::kDivider, {{-20, 2}, {20, 2}}, 0.1)},
          style);
  const cv::Mat& im = canvas.image();
  // y = -5 is column 200, y = 2 is column 130; row 250 is x = 5.
  EXPECT_TRUE(Near(im.at<cv::Vec3b>(250, 200), ClassColour(MapClass::kBoundary)));
  EXPECT_TRUE(Near(im.at<cv::Vec3b>(250, 130), ClassColour(MapClass::kDivider)));
  EXPECT_TRUE(Near(im.at<cv::Vec3b>(250, 165), cv::Scalar(255, 255, 255), 0));  // between
}

TEST(DrawMap, EllipseRadiusIsOneSigma) {
  // b = 1 m -> sigma = 1.414 m = 14.1 px at 10 px/m: the ring crosses column 150 + 14.
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  MapStyle style;
  style.draw_vertices = false;
  style.fade_by_confidence = false;
  MapElement e = Line(MapClass::kPedCrossing, {{0, 0}}, 1.0);
  DrawMap(canvas, {e}, style);
  // The ellipse is filled: its edge is the first ink met coming in from outside.
  auto edge = [](const cv::Mat& im) {
    for (int u = 180; u > 150; --u)
      if (im.at<cv::Vec3b>(300, u) != cv::Vec3b(255, 255, 255)) return u;
    return -1;
  };
  const int outer = edge(canvas.image());
  EXPECT_NEAR(outer, 150 + 14, 1);
  EXPECT_NE(canvas.image().at<cv::Vec3b>(300, 157), cv::Vec3b(255, 255, 255));  // filled
  // A quarter of b: the ring is four times closer (anti-aliasing blurs it by about a pixel).
  BevCanvas wide(BevView{60.0, 30.0, 10.0});
  DrawMap(wide, {Line(MapClass::kPedCrossing, {{0, 0}}, 0.25)}, style);
  const int inner = edge(wide.image());
  EXPECT_NEAR(inner, 150 + 3.5, 2);
  EXPECT_LT(inner, outer - 8);
}

TEST(DrawMap, AnEllipseFarBelowAPixelStillShows) {
  // b = 1 cm is 0.14 px at 10 px/m: drawn at the 1.5 px floor, so a sure vertex is visible.
  auto inked = [](bool ellipses) {
    BevCanvas canvas(BevView{60.0, 30.0, 10.0});
    MapStyle style;
    style.draw_vertices = false;
    style.draw_ellipses = ellipses;
    style.line_width_px = 0.0;
    style.fade_by_confidence = false;
    DrawMap(canvas, {Line(MapClass::kPedCrossing, {{0, 0}}, 0.01)}, style);
    int n = 0;
    for (int v = 295; v <= 305; ++v)
      for (int u = 145; u <= 155; ++u)
        n += canvas.image().at<cv::Vec3b>(v, u) != cv::Vec3b(255, 255, 255);
    return n;
  };
  EXPECT_GE(inked(true), inked(false) + 4);
}

int InkAcross(const cv::Mat& im, int row, int u0, int u1) {
  int n = 0;
  for (int u = u0; u < u1; ++u) n += im.at<cv::Vec3b>(row, u) != cv::Vec3b(255, 255, 255);
  return n;
}

TEST(DrawPrediction, MoreProbableModesAreDrawnWider) {
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  AgentPrediction pred;
  TrajectoryMode left, right;
  left.probability = 0.9;
  right.probability = 0.1;
  for (int k = 1; k <= 30; ++k) {
    left.steps.push_back({0.5 * k, 5.0, 0.1, 0.1});
    right.steps.push_back({0.5 * k, -5.0, 0.1, 0.1});
  }
  pred.modes = {left, right};
  // Ego at global (100, 50) heading +x: global (100 + x, 50 + y) is ego (x, y).
  for (auto& m : pred.modes)
    for (auto& s : m.steps) s.x += 100.0, s.y += 50.0;
  DrawPrediction(canvas, pred, Pose2{100.0, 50.0, 0.0});
  const cv::Mat& im = canvas.image();
  const int row = 200;  // x = 10 m
  EXPECT_GT(InkAcross(im, row, 90, 110), InkAcross(im, row, 190, 210));
  EXPECT_GT(InkAcross(im, row, 190, 210), 0);
}

TEST(DrawTrueFuture, DashedLineEndsInAMarkerInTheEgoFrame) {
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  std::vector<Eigen::Vector2d> future;
  for (int k = 1; k <= 30; ++k) future.emplace_back(100.0 + 0.5 * k, 50.0 - 5.0);  // y = -5 m
  DrawTrueFuture(canvas, future, Pose2{100.0, 50.0, 0.0}, {0, 0, 0});
  const cv::Mat& im = canvas.image();
  EXPECT_NE(im.at<cv::Vec3b>(150, 200), cv::Vec3b(255, 255, 255));  // end marker at (15, -5)
  int inked = 0;
  for (int row = 160; row < 300; ++row)
    inked += im.at<cv::Vec3b>(row, 200) != cv::Vec3b(255, 255, 255);
  EXPECT_GT(inked, 40);   // drawn along x = 0.5 .. 15 m
  EXPECT_LT(inked, 140);  // but dashed
}

TEST(DrawGrid, LinesEveryTenMetresThroughTheEgo) {
  BevCanvas canvas(BevView{60.0, 30.0, 10.0});
  DrawGrid(canvas, 10.0, {0, 0, 0});
  const cv::Mat& im = canvas.image();
  EXPECT_NE(im.at<cv::Vec3b>(300, 20), cv::Vec3b(255, 255, 255));   // x = 0
  EXPECT_NE(im.at<cv::Vec3b>(200, 20), cv::Vec3b(255, 255, 255));   // x = 10 m
  EXPECT_NE(im.at<cv::Vec3b>(50, 150), cv::Vec3b(255, 255, 255));   // y = 0
  EXPECT_NE(im.at<cv::Vec3b>(50, 50), cv::Vec3b(255, 255, 255));    // y = 10 m
  EXPECT_EQ(im.at<cv::Vec3b>(250, 100), cv::Vec3b(255, 255, 255));  // x = 5, y = 5: empty
}

TEST(SideBySide, PadsToTheTallestAndKeepsOrder) {
  cv::Mat a(10, 20, CV_8UC3, cv::Scalar(0, 0, 255)), b(30, 5, CV_8UC3, cv::Scalar(255, 0, 0));
  const cv::Mat out = SideBySide({a, b}, 4);
  EXPECT_EQ(out.rows, 30);
  EXPECT_EQ(out.cols, 29);
  EXPECT_EQ(out.at<cv::Vec3b>(5, 5), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(out.at<cv::Vec3b>(25, 26), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(out.at<cv::Vec3b>(25, 5), cv::Vec3b(255, 255, 255));
}

}  // namespace
}  // namespace mapunc::viz
