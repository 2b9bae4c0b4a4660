#include "hitmap/map/SeenMask.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hitmap/common/Error.h"

using hitmap::Vec2;
using hitmap::map::CellClass;
using hitmap::map::SeenMask;
using hitmap::map::WindowGrid;

namespace {

WindowGrid window(int size, double res, double x0, double y0) {
  WindowGrid g;
  g.size = size;
  g.resolution_m = res;
  g.origin_O = Vec2(x0, y0);
  return g;
}

}  // namespace

TEST(SeenMask, RemembersKnownCellsAcrossWindowMovesIncludingNegativeCoordinatesAndTileBorders) {
  SeenMask mask;
  // A 10-cell window at cell (-5, -70) (0.1 m cells): crosses the tile border at x = 0 and lies below y = -64.
  const WindowGrid a = window(10, 0.1, -0.5, -7.0);
  std::vector<CellClass> classes(a.cellCount(), CellClass::Unknown);
  classes[a.index(0, 0)] = CellClass::Traversable;     // cell (-5, -70)
  classes[a.index(4, 3)] = CellClass::NonTraversable;  // cell (-1, -67)
  classes[a.index(5, 9)] = CellClass::Traversable;     // cell (0, -61)
  mask.mark(a, classes);
  EXPECT_TRUE(mask.seen(-5, -70));
  EXPECT_TRUE(mask.seen(-1, -67));
  EXPECT_TRUE(mask.seen(0, -61));
  EXPECT_FALSE(mask.seen(-4, -70));
  EXPECT_FALSE(mask.seen(-5, -70 + 64));  // same bit, other tile
  EXPECT_EQ(mask.tileCount(), 2u);         // tiles (-1, -2) and (0, -1): only where a cell was marked

  // The window moved by (+3, +2) cells: the unrolled mask shows the remembered cells at their new indices.
  const WindowGrid b = window(10, 0.1, -0.2, -6.8);
  std::vector<std::uint8_t> out;
  mask.unroll(b, out);
  ASSERT_EQ(out.size(), b.cellCount());
  std::size_t count = 0;
  for (std::uint8_t v : out) count += v;
  EXPECT_EQ(count, 2u);                    // (-5, -70) is outside the moved window
  EXPECT_EQ(out[b.index(1, 1)], 1);        // (-1, -67)
  EXPECT_EQ(out[b.index(2, 7)], 1);        // (0, -61)
  EXPECT_GT(mask.memoryBytes(), 2u * 512u);  // 64 x 64 bits a tile

  mask.clear();
  EXPECT_FALSE(mask.seen(-1, -67));
  EXPECT_EQ(mask.tileCount(), 0u);
}

TEST(SeenMask, RefusesAResolutionChangeAndAMismatchedClassVector) {
  SeenMask mask;
  const WindowGrid a = window(4, 0.1, 0.0, 0.0);
  mask.mark(a, std::vector<CellClass>(a.cellCount(), CellClass::Traversable));
  try {
    mask.mark(window(4, 0.2, 0.0, 0.0), std::vector<CellClass>(16, CellClass::Traversable));
    FAIL() << "resolution change accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("SeenMask: the window's resolution changed"), std::string::npos) << e.what();
  }
  try {
    mask.mark(a, std::vector<CellClass>(3, CellClass::Traversable));
    FAIL() << "short class vector accepted";
  } catch (const hitmap::Error& e) {
    EXPECT_NE(std::string(e.what()).find("SeenMask: 3 classes for a window of 16 cells"), std::string::npos) << e.what();
  }
}

TEST(SeenMask, ForgetsTheTilesNoMarkTouchedForForgetAfterMarks) {
  // Two places 20 m apart (tiles (0, 0) and (3, 0) of 6.4 m): the robot marks the first once, then the second
  // every frame. With forget_after_marks 3 the first tile goes on the third mark after its last one; the second,
  // touched every time, stays. Without forgetting both stay.
  const WindowGrid here = window(10, 0.1, 0.0, 0.0), there = window(10, 0.1, 20.0, 0.0);
  const std::vector<CellClass> known(here.cellCount(), CellClass::Traversable);
  SeenMask forgetting(3), keeping;
  for (SeenMask* m : {&forgetting, &keeping}) m->mark(here, known);  // mark 1 touches tile (0, 0)
  for (int k = 2; k <= 3; ++k) {
    for (SeenMask* m : {&forgetting, &keeping}) m->mark(there, known);
    EXPECT_TRUE(forgetting.seen(0, 0)) << "mark " << k;  // 1 and 2 marks since: kept
  }
  for (SeenMask* m : {&forgetting, &keeping}) m->mark(there, known);  // mark 4: 3 marks since tile (0, 0)'s last
  EXPECT_FALSE(forgetting.seen(0, 0));
  EXPECT_TRUE(forgetting.seen(200, 0));
  EXPECT_EQ(forgetting.tileCount(), 1u);
  EXPECT_TRUE(keeping.seen(0, 0));
  EXPECT_EQ(keeping.tileCount(), 2u);
  EXPECT_LT(forgetting.memoryBytes(), keeping.memoryBytes());
  // Marked again, the place is remembered anew; clear() restarts the count.
  forgetting.mark(here, known);
  EXPECT_TRUE(forgetting.seen(0, 0));
  forgetting.clear();
  EXPECT_EQ(forgetting.tileCount(), 0u);
}
