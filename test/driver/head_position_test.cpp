// Tests of HeadPosition: the head follows absolute and relative moves, homing, G92 shifts, inches,
// and counts layers from ;LAYER_CHANGE.
#include <gtest/gtest.h>

#include "nonplanar_slicer/driver/head_position.hpp"

namespace nps::driver {
namespace {

void expect_at(const HeadPosition& head, double x, double y, double z) {
  EXPECT_DOUBLE_EQ(head.x_mm(), x);
  EXPECT_DOUBLE_EQ(head.y_mm(), y);
  EXPECT_DOUBLE_EQ(head.z_mm(), z);
}

TEST(HeadPosition, StartsAtHome) {
  HeadPosition head;
  expect_at(head, 0, 0, 0);
  EXPECT_EQ(head.layer(), -1);
}

TEST(HeadPosition, FollowsAbsoluteMovesAxisByAxis) {
  HeadPosition head;
  head.on_acknowledged_line("G1 X10.5 Y20 F3000");
  expect_at(head, 10.5, 20, 0);
  head.on_acknowledged_line("G0 Z0.3");
  expect_at(head, 10.5, 20, 0.3);
  head.on_acknowledged_line("G1 X12 E1.234 ; perimeter");
  expect_at(head, 12, 20, 0.3);
  head.on_acknowledged_line("g1x1y2z3");
  expect_at(head, 1, 2, 3);
}

TEST(HeadPosition, RelativeMovesAddUp) {
  HeadPosition head;
  head.on_acknowledged_line("G1 X10 Y10 Z1");
  head.on_acknowledged_line("G91");
  head.on_acknowledged_line("G1 Z0.2 E-1");
  head.on_acknowledged_line("G1 X-2.5");
  expect_at(head, 7.5, 10, 1.2);
  head.on_acknowledged_line("G90");
  head.on_acknowledged_line("G1 X1");
  expect_at(head, 1, 10, 1.2);
}

TEST(HeadPosition, HomingZeroesTheNamedAxesOrAll) {
  HeadPosition head;
  head.on_acknowledged_line("G1 X10 Y20 Z30");
  head.on_acknowledged_line("G28 X");
  expect_at(head, 0, 20, 30);
  head.on_acknowledged_line("G28");
  expect_at(head, 0, 0, 0);
}

TEST(HeadPosition, G92ShiftsTheCoordinatesNotTheHead) {
  HeadPosition head;
  head.on_acknowledged_line("G1 X10");
  head.on_acknowledged_line("G92 X0 E0");
  expect_at(head, 10, 0, 0);
  head.on_acknowledged_line("G1 X5");
  expect_at(head, 15, 0, 0);
  head.on_acknowledged_line("G28 X");
  head.on_acknowledged_line("G1 X5");
  expect_at(head, 5, 0, 0);
}

TEST(HeadPosition, InchesAreConverted) {
  HeadPosition head;
  head.on_acknowledged_line("G20");
  head.on_acknowledged_line("G1 X1 Y0.5");
  expect_at(head, 25.4, 12.7, 0);
  head.on_acknowledged_line("G21");
  head.on_acknowledged_line("G1 X1");
  expect_at(head, 1, 12.7, 0);
}

TEST(HeadPosition, OtherCommandsAndCommentsDoNotMoveTheHead) {
  HeadPosition head;
  head.on_acknowledged_line("G1 X1 Y2 Z3");
  head.on_acknowledged_line("M104 S210 X99");
  head.on_acknowledged_line("; G1 X50");
  head.on_acknowledged_line("G4 P100");
  head.on_acknowledged_line("G1 (X40) Y4");
  head.on_acknowledged_line("");
  expect_at(head, 1, 4, 3);
}

TEST(HeadPosition, CountsLayersFromLayerChangeComments) {
  HeadPosition head;
  head.on_acknowledged_line(";LAYER_CHANGE");
  head.on_acknowledged_line(";Z:0.3");
  EXPECT_EQ(head.layer(), 0);
  head.on_acknowledged_line("G1 X1 ; LAYER_CHANGE is not the whole comment here? it is not");
  EXPECT_EQ(head.layer(), 0);
  head.on_acknowledged_line(" ;LAYER_CHANGE ");
  EXPECT_EQ(head.layer(), 1);
  head.start_job();
  EXPECT_EQ(head.layer(), -1);
  expect_at(head, 1, 0, 0);
}

}  // namespace
}  // namespace nps::driver
