// The boundary raster of MapContext: per cell the nearest segment and the close ones.
#include "prediction/map_context.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "tests/prediction/test_maps.hpp"
#include "tests/support/shipped_config.hpp"

namespace mapunc::prediction {
namespace {

using mapunc::testing::ShippedPredictorOptions;
using testing::Line;
using testing::MakeMap;

std::vector<int> CloseList(const MapContext& ctx, const Eigen::Vector2d& p) {
  const MapContext::Cell* cell = ctx.CellAt(p);
  if (!cell) return {};
  const MapContext::SegmentRange r = ctx.CloseTo(*cell);
  return std::vector<int>(r.begin(), r.end());
}

// Two boundaries 0.8 m apart along x, 10 m long, 1 m per segment: segments 0-9 on y = 0,
// 10-19 on y = 0.8.
MapContext TwoBoundaries() {
  return MapContext::Build(
      MakeMap({Line(1, MapClass::kBoundary, {{0.0, 0.0}, {10.0, 0.0}}, 0.1, 0.1, 11),
               Line(2, MapClass::kBoundary, {{0.0, 0.8}, {10.0, 0.8}}, 0.1, 0.1, 11)}),
      ShippedPredictorOptions());
}

TEST(MapContextRaster, ACellListsTheSegmentsCloseToItInIndexOrderAndItsNearest) {
  const MapContext ctx = TwoBoundaries();
  ASSERT_EQ(ctx.segments().size(), 20u);
  const Eigen::Vector2d p(5.3, 0.3);
  const std::vector<int> close = CloseList(ctx, p);
  ASSERT_FALSE(close.empty());
  for (size_t k = 1; k < close.size(); ++k) EXPECT_LT(close[k - 1], close[k]);
  // Both lines pass within the close reach of this cell: segments of each are listed.
  bool first_line = false, second_line = false;
  for (int i : close) (i < 10 ? first_line : second_line) = true;
  EXPECT_TRUE(first_line);
  EXPECT_TRUE(second_line);
  // The segment under the cell is in the list; one 4 m along the line is not.
  EXPECT_NE(std::find(close.begin(), close.end(), 5), close.end());
  EXPECT_EQ(std::find(close.begin(), close.end(), 1), close.end());
  // The cell's centre (5.5, 0.5) is nearer the second line.
  EXPECT_EQ(ctx.CellAt(p)->nearest, 15);
}

TEST(MapContextRaster, FarCellsHaveNoSegmentAndOutsideTheRasterIsNull) {
  const MapContext ctx = TwoBoundaries();
  // 2.5 m to the side: beyond the close reach, within the near one.
  const MapContext::Cell* side = ctx.CellAt({5.3, -2.7});
  ASSERT_NE(side, nullptr);
  EXPECT_TRUE(CloseList(ctx, {5.3, -2.7}).empty());
  EXPECT_EQ(side->nearest, 5);
  EXPECT_EQ(ctx.CellAt({500.0, 0.0}), nullptr);
}

TEST(MapContextRaster, ACopyListsTheSameSegments) {
  std::vector<int> before;
  MapContext copy;
  {
    const MapContext ctx = TwoBoundaries();
    before = CloseList(ctx, {5.3, 0.3});
    copy = ctx;
  }
  EXPECT_EQ(CloseList(copy, {5.3, 0.3}), before);
}

}  // namespace
}  // namespace mapunc::prediction
