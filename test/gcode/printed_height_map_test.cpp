// Tests of PrintedHeightMap: what a marked extrusion reports to travels over and beside it.
#include "nonplanar_slicer/gcode/printed_height_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace nps {
namespace {

PrintedHeightMap empty_map() { return PrintedHeightMap(Vec2(0, 0), Vec2(100, 100), 0.25); }

TEST(PrintedHeightMap, NothingPrintedIsMinusInfinity) {
  PrintedHeightMap map = empty_map();
  EXPECT_EQ(map.max_height_near({10, 10, 1}, {20, 20, 1}, 0.2), -INFINITY);
  EXPECT_TRUE(map.move_stays_above({10, 10, 0}, {20, 20, 0}, 0.2));
}

TEST(PrintedHeightMap, TravelAcrossALineSeesItsHeight) {
  PrintedHeightMap map = empty_map();
  map.add_extrusion({50, 10, 5}, {50, 90, 5}, 0.225);
  EXPECT_DOUBLE_EQ(map.max_height_near({40, 50, 1}, {60, 50, 1}, 0.2), 5.0);
  EXPECT_FALSE(map.move_stays_above({40, 50, 4.9}, {60, 50, 4.9}, 0.2));
  EXPECT_TRUE(map.move_stays_above({40, 50, 5.0}, {60, 50, 5.0}, 0.2)) << "level with the top";
  // Far to the side of the line nothing is printed.
  EXPECT_EQ(map.max_height_near({40, 50, 1}, {48, 50, 1}, 0.2), -INFINITY);
}

TEST(PrintedHeightMap, SlopedLineKeepsItsLocalHeight) {
  PrintedHeightMap map = empty_map();
  map.add_extrusion({20, 50, 1}, {40, 50, 3}, 0.225);
  // Over the low end the map is close to the low Z, not the top of the line.
  EXPECT_LT(map.max_height_near({20.5, 40, 0}, {20.5, 60, 0}, 0.2), 1.2);
  EXPECT_GE(map.max_height_near({20.5, 40, 0}, {20.5, 60, 0}, 0.2), 1.05);
  // Descending along the line exactly at its height would graze it: refused (safe side).
  EXPECT_FALSE(map.move_stays_above({40, 50, 3}, {20, 50, 1}, 0.2));
  // Rising from its end away from it is fine.
  EXPECT_TRUE(map.move_stays_above({40, 50, 3}, {45, 50, 4}, 0.2));
}

TEST(PrintedHeightMap, HugeAreaGetsCoarserCells) {
  PrintedHeightMap map(Vec2(0, 0), Vec2(5000, 5000), 0.25);
  EXPECT_GT(map.cell_mm(), 0.25);
  const double cells = std::pow(5000.0 / map.cell_mm() + 1.0, 2);
  EXPECT_LE(cells, static_cast<double>(PrintedHeightMap::kMaxCells));
}

}  // namespace
}  // namespace nps
