#include "mapping/bev_memory.hpp"

#include <gtest/gtest.h>

#include "mapping/ground_renderer.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::mapping {
namespace {

using mapunc::testing::ShippedMapperOptions;

constexpr int64_t kFrameNs = 100'000'000;

struct Fixture {
  MapperOptions opt = ShippedMapperOptions();
  BevGrid grid = BevGrid::Make(60.0, 30.0, 0.15);
  GroundLookup lookup{NuScenesRig(), grid, opt.bev, opt.uncertainty};

  // A BEV of grey 60 seen wherever the rig sees, with a bright cell at ego
  // point `mark` (if seen) and the cells with x in [hide_lo, hide_hi] unseen.
  BevImage Frame(const Eigen::Vector2d& mark, double hide_lo = 1e9, double hide_hi = -1e9) const {
    BevImage b;
    b.gray = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(60));
    b.observed = cv::Mat(grid.rows, grid.cols, CV_8UC1, cv::Scalar(0));
    b.camera = cv::Mat(grid.rows, grid.cols, CV_8SC1, cv::Scalar(-1));
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const Eigen::Vector2d p = grid.CellCentre(r, c);
        const auto& cell = lookup.Cell(r, c);
        if (cell.best.camera < 0 || (p.x() >= hide_lo && p.x() <= hide_hi)) continue;
        b.observed.at<uint8_t>(r, c) = 255;
        b.camera.at<int8_t>(r, c) = cell.best.camera;
      }
    // A 5 x 5 cell patch (0.75 m), so resampling leaves its centre bright.
    const Eigen::Vector2d g = grid.ToGrid(mark);
    const int r = static_cast<int>(g.x()), c = static_cast<int>(g.y());
    for (int dr = -2; dr <= 2; ++dr)
      for (int dc = -2; dc <= 2; ++dc)
        if (r + dr >= 0 && r + dr < grid.rows && c + dc >= 0 && c + dc < grid.cols &&
            b.observed.at<uint8_t>(r + dr, c + dc))
          b.gray.at<uint8_t>(r + dr, c + dc) = 220;
    return b;
  }
  int At(const BevImage& b, const Eigen::Vector2d& p) const {
    const Eigen::Vector2d g = grid.ToGrid(p);
    return b.gray.at<uint8_t>(static_cast<int>(g.x()), static_cast<int>(g.y()));
  }
  bool Seen(const BevImage& b, const Eigen::Vector2d& p) const {
    const Eigen::Vector2d g = grid.ToGrid(p);
    return b.observed.at<uint8_t>(static_cast<int>(g.x()), static_cast<int>(g.y())) != 0;
  }
};

// The mark lies at global (110.075, 3.075); the ego drives along +x.
Eigen::Vector2d MarkInEgo(const Pose2& ego) { return ego.FromParent({110.075, 3.075}); }

TEST(BevMemory, GroundHiddenNowIsShownWhereItWasSeenBeforeMovedByTheEgoMotion) {
  Fixture f;
  BevMemory memory(0.8, 0.3, f.opt.bev.max_gsd_m);
  const Pose2 a{100.0, 0.0, 0.0}, b{101.5, 0.0, 0.0};
  memory.Fuse(f.Frame(MarkInEgo(a)), f.lookup, a, 0);
  // Next frame: 1.5 m on, the mark's surroundings hidden (a car).
  const BevImage fused = memory.Fuse(f.Frame(MarkInEgo(b), 7.0, 12.0), f.lookup, b, kFrameNs);
  const Eigen::Vector2d mark = MarkInEgo(b);  // (8.575, 3.075) in the current frame
  ASSERT_TRUE(f.Seen(fused, mark));
  EXPECT_GT(f.At(fused, mark), 150);
  EXPECT_LT(f.At(fused, mark + Eigen::Vector2d(1.5, 0.0)), 70);  // not where it was in the frame
  EXPECT_EQ(fused.camera.at<int8_t>(static_cast<int>(f.grid.ToGrid(mark).x()),
                                    static_cast<int>(f.grid.ToGrid(mark).y())),
            -1);
}

TEST(BevMemory, TheWarpFollowsATurningEgo) {
  Fixture f;
  BevMemory memory(0.8, 0.3, f.opt.bev.max_gsd_m);
  const Pose2 a{100.0, 0.0, 0.3}, b{101.4, 0.45, 0.36};
  memory.Fuse(f.Frame(MarkInEgo(a)), f.lookup, a, 0);
  const BevImage fused = memory.Fuse(f.Frame(MarkInEgo(b), 5.0, 14.0), f.lookup, b, kFrameNs);
  // The bright patch, resampled, is centred within a fifth of a cell of where
  // its painted cells lie now.
  const Eigen::Vector2d g = f.grid.ToGrid(MarkInEgo(a));
  const Eigen::Vector2d painted =
      b.FromParent(a.ToParent(f.grid.CellCentre(static_cast<int>(g.x()), static_cast<int>(g.y()))));
  const Eigen::Vector2d h = f.grid.ToGrid(painted);
  double mass = 0.0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int r = static_cast<int>(h.x()) - 8; r <= static_cast<int>(h.x()) + 8; ++r)
    for (int c = static_cast<int>(h.y()) - 8; c <= static_cast<int>(h.y()) + 8; ++c) {
      const double m = std::max(0, fused.gray.at<uint8_t>(r, c) - 60);
      mass += m, centre += m * f.grid.CellCentre(r, c);
    }
  ASSERT_GT(mass, 0.0);
  EXPECT_LT((centre / mass - painted).norm(), 0.03);
}

TEST(BevMemory, TheFinerViewDominatesAndAChangeShowsWithinFrames) {
  Fixture f;
  BevMemory memory(0.8, 0.3, f.opt.bev.max_gsd_m);
  const Pose2 ego{100.0, 0.0, 0.0};
  const Eigen::Vector2d mark = MarkInEgo(ego);
  BevImage fused;
  for (int k = 0; k < 3; ++k) fused = memory.Fuse(f.Frame(mark), f.lookup, ego, k * kFrameNs);
  EXPECT_GT(f.At(fused, mark), 210);
  // With the memory not counted where a camera sees the cell, the current view alone.
  BevMemory current_only(0.8, 0.0, f.opt.bev.max_gsd_m);
  for (int k = 0; k < 3; ++k) current_only.Fuse(f.Frame(mark), f.lookup, ego, k * kFrameNs);
  EXPECT_EQ(f.At(current_only.Fuse(f.Frame({0.0, -50.0}), f.lookup, ego, 3 * kFrameNs), mark), 60);
  // The mark is gone (it was a car): the same view weighs as much now as the
  // decayed memory, the next frames more.
  std::vector<int> seen;
  for (int k = 3; k < 8; ++k)
    seen.push_back(f.At(memory.Fuse(f.Frame({0.0, -50.0}), f.lookup, ego, k * kFrameNs), mark));
  EXPECT_GT(seen[0], 100);
  for (size_t k = 1; k < seen.size(); ++k) EXPECT_LT(seen[k], seen[k - 1]);
  EXPECT_LT(seen.back(), 100);
}

TEST(BevMemory, ForgottenWhenUnseenLongAfterAGapAndOnReset) {
  Fixture f;
  const Pose2 ego{100.0, 0.0, 0.0};
  const Eigen::Vector2d mark = MarkInEgo(ego);
  auto hidden = [&] { return f.Frame(mark, 7.0, 12.0); };
  {
    BevMemory memory(0.8, 0.3, f.opt.bev.max_gsd_m);
    memory.Fuse(f.Frame(mark), f.lookup, ego, 0);
    int frames_seen = 0;
    for (int k = 1; k < 200; ++k)
      frames_seen += f.Seen(memory.Fuse(hidden(), f.lookup, ego, k * kFrameNs), mark);
    EXPECT_GT(frames_seen, 3);
    EXPECT_LT(frames_seen, 199);
  }
  {
    BevMemory memory(0.8, 0.3, f.opt.bev.max_gsd_m);
    memory.Fuse(f.Frame(mark), f.lookup, ego, 0);
    EXPECT_FALSE(f.Seen(memory.Fuse(hidden(), f.lookup, ego, 15 * kFrameNs), mark));  // 1.5 s gap
  }
  {
    BevMemory memory(0.8, 0.3, f.opt.bev.max_gsd_m);
    memory.Fuse(f.Frame(mark), f.lookup, ego, 0);
    memory.Reset();
    EXPECT_FALSE(f.Seen(memory.Fuse(hidden(), f.lookup, ego, kFrameNs), mark));
  }
}

}  // namespace
}  // namespace mapunc::mapping
