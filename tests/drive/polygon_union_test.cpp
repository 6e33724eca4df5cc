// The union that does not lose area (drive/polygon_union.*).
#include "drive/polygon_union.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace mapunc::drive {
namespace {

namespace bg = boost::geometry;

BMultiPolygon FromWkt(const std::string& wkt) {
  BMultiPolygon m;
  bg::read_wkt(wkt, m);
  return m;
}

// A pair from a dev drive's ground truth (seed 23, one frame), as the tree of
// unions had it in the ego frame: a road patch, and a strip sharing its right
// edge exactly with a second piece touching the strip in one corner.
const char* const kPatch =
    "MULTIPOLYGON(((-6.9989014692869755 12.126616288056137,23.732060461773237 "
    "12.126599028648073,23.732051350492657 -4.0466716881418776,-6.9989105805680083 "
    "-4.0466544287337696,-30 -4.0466418548041911,-30 12.126628945860954,-6.9989014692869755 "
    "12.126616288056137)))";
const char* const kStripAndCorner =
    "MULTIPOLYGON(((30 -4.04667498933554,23.732051350492657 -4.0466716881418776,23.732060461773237 "
    "12.126599028648073,30 12.126595705637731,30 -4.04667498933554)),((30 -4.04667498933554,30 "
    "-15,26.982045906881982 -15,26.982051871415795 -4.0466731973902492,30 -4.04667498933554)))";

TEST(PolygonUnion, NearlyCollinearSharedEdgesLoseNoArea) {
  const BMultiPolygon a = FromWkt(kPatch), b = FromWkt(kStripAndCorner);
  ASSERT_TRUE(bg::is_valid(a));
  ASSERT_TRUE(bg::is_valid(b));
  // The two only touch, so the union's area is the sum of theirs.
  const double expected = bg::area(a) + bg::area(b);
  // With Boost 1.74 (Debian 12) the plain union of this pair has the right
  // area but self-intersecting rings, and every later union with it lost
  // area (the ground truth then kept the larger input and lost the rest).
  const BMultiPolygon u = UniteChecked(a, b);
  EXPECT_TRUE(bg::is_valid(u));
  EXPECT_NEAR(bg::area(u), expected, 1e-2);
  // Nothing of either input is lost.
  for (const BMultiPolygon* in : {&a, &b}) {
    BMultiPolygon lost;
    bg::difference(*in, u, lost);
    EXPECT_LT(bg::area(lost), 1e-3);
  }
}

TEST(PolygonUnion, OrdinaryUnionsAreExact) {
  const BMultiPolygon a = FromWkt("MULTIPOLYGON(((0 0,0 10,10 10,10 0,0 0)))");
  const BMultiPolygon b = FromWkt("MULTIPOLYGON(((5 5,5 15,15 15,15 5,5 5)))");
  const BMultiPolygon u = UniteChecked(a, b);
  EXPECT_TRUE(bg::is_valid(u));
  EXPECT_DOUBLE_EQ(bg::area(u), 175.0);
  ASSERT_EQ(u.size(), 1u);
  for (const BPoint& v : u.front().outer())  // every vertex is an input corner or crossing
    EXPECT_TRUE(std::fmod(v.x(), 5.0) == 0.0 && std::fmod(v.y(), 5.0) == 0.0)
        << v.x() << ", " << v.y();
}

}  // namespace
}  // namespace mapunc::drive
