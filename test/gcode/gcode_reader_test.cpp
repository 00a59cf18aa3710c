// Tests of read_gcode: Marlin modes, filament bookkeeping, slicer tags and clear errors.
#include <gtest/gtest.h>

#include "nonplanar_slicer/common/error.hpp"
#include "nonplanar_slicer/gcode/gcode_reader.hpp"
#include "support/input_error_expectation.hpp"

namespace nps {
namespace {

TEST(GcodeReader, AbsoluteAndRelativeEGiveTheSameFilamentPositions) {
  const ParsedGcode absolute = read_gcode_text(
      "M82\nG92 E0\nG1 X10 E1 F1200\nG1 E0 F2100\nG1 X20\nG1 E1\nG1 X30 E2\nG92 E0\nG1 X40 E1\n");
  const ParsedGcode relative = read_gcode_text(
      "M83\nG1 X10 E1 F1200\nG1 E-1 F2100\nG1 X20\nG1 E1\nG1 X30 E1\nG1 X40 E1\n");
  ASSERT_EQ(absolute.moves.size(), relative.moves.size());
  for (std::size_t i = 0; i < absolute.moves.size(); ++i) {
    EXPECT_DOUBLE_EQ(absolute.moves[i].e_to, relative.moves[i].e_to) << "move " << i;
  }
  EXPECT_DOUBLE_EQ(absolute.moves.back().e_to, 3.0) << "G92 does not reset the filament count";
  EXPECT_TRUE(absolute.moves[1].is_retract);
  EXPECT_FALSE(absolute.moves[1].is_travel);
  EXPECT_TRUE(absolute.moves[2].is_travel);
  EXPECT_TRUE(absolute.moves[3].is_unretract);
  EXPECT_TRUE(absolute.moves[4].is_extrusion);
  EXPECT_DOUBLE_EQ(absolute.moves[1].feedrate_mm_s, 35.0);
}

TEST(GcodeReader, G91MakesEveryAxisRelativeUntilG90) {
  const ParsedGcode parsed = read_gcode_text("G1 X10 Y10 Z1 E5\nG91\nG1 Z2 E-1\nG90\nG1 X0 E5\n");
  ASSERT_EQ(parsed.moves.size(), 3u);
  EXPECT_TRUE(parsed.moves[1].to.isApprox(Vec3(10, 10, 3)));
  EXPECT_DOUBLE_EQ(parsed.moves[1].e_to, 4.0);
  EXPECT_DOUBLE_EQ(parsed.moves[2].e_to, 5.0) << "back in absolute E, E5 is 1 mm forward";
}

TEST(GcodeReader, TagsMovesWithLayerTypeAndWidth) {
  const ParsedGcode parsed = read_gcode_text(
      "G1 Z5\n;LAYER_CHANGE\n;Z:0.2\n;TYPE:Perimeter\n;WIDTH:0.45\nG1 X1 E1\n"
      ";LAYER_CHANGE\n;TYPE:Gap fill\nG1 X2 E2 ; comment ;TYPE:ignored\n");
  ASSERT_EQ(parsed.moves.size(), 3u);
  EXPECT_EQ(parsed.moves[0].layer, -1);
  EXPECT_EQ(parsed.moves[1].layer, 0);
  EXPECT_EQ(parsed.moves[1].type, "Perimeter");
  EXPECT_DOUBLE_EQ(parsed.moves[1].width_mm, 0.45);
  EXPECT_EQ(parsed.moves[2].layer, 1);
  EXPECT_EQ(parsed.moves[2].type, "Gap fill");
  EXPECT_EQ(parsed.moves[2].line, 9);
  EXPECT_EQ(parsed.layer_count, 2);
}

TEST(GcodeReader, AcceptsHostProtocolLinesAndCompactWords) {
  const ParsedGcode parsed = read_gcode_text("N1 G28*18\nN2 G01X5.5Y-2E.25F600*99\nM104 S200\n");
  ASSERT_EQ(parsed.moves.size(), 1u);
  EXPECT_TRUE(parsed.moves[0].to.isApprox(Vec3(5.5, -2, 0)));
  EXPECT_DOUBLE_EQ(parsed.moves[0].e_to, 0.25);
  EXPECT_DOUBLE_EQ(parsed.moves[0].feedrate_mm_s, 10.0);
  ASSERT_EQ(parsed.commands.size(), 2u);
  EXPECT_EQ(parsed.commands[0].code, "G28");
  EXPECT_EQ(parsed.commands[1].code, "M104");
  EXPECT_EQ(parsed.commands[1].text, "M104 S200");
  EXPECT_EQ(parsed.commands[1].move_index, 1u);
}

TEST(GcodeReader, HomingAndInchesMovePositions) {
  const ParsedGcode parsed = read_gcode_text("G1 X10 Y10 Z10\nG28 X\nG1 Z11\nG20\nG1 X1\n");
  ASSERT_EQ(parsed.moves.size(), 3u);
  EXPECT_TRUE(parsed.moves[1].from.isApprox(Vec3(0, 10, 10)));
  EXPECT_NEAR(parsed.moves[2].to.x(), 25.4, 1e-12);
}

TEST(GcodeReader, BadInputNamesTheLine) {
  try {
    read_gcode_text("G28\nG1 X10\nG1 Xabc\n", "part.gcode");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "part.gcode: line 3: bad number 'abc' for X");
  }
  EXPECT_THROW(read_gcode_text("G2 X10 Y10 I5 J0\n"), InputError);
  EXPECT_THROW(read_gcode_text("G1 X1 F0\n"), InputError);
  EXPECT_THROW(read_gcode_text(";WIDTH:wide\n"), InputError);
}

// Found by fuzz_gcode: every number was finite, but two relative moves of 300 nines summed to
// infinity and a tiny positive F rounded to 0 mm/s, and the time estimate then computed with them.
TEST(GcodeReader, PositionsThatOverflowAreErrorsNamingTheLine) {
  const std::string huge(308, '9');
  EXPECT_TRUE(testing::throws_input_error([&] { read_gcode_text("G91\nG1 X" + huge + "\nG1 X" + huge + "\n", "big.gcode"); },
                                          {"big.gcode", "line 3", "finite"}));
  EXPECT_TRUE(testing::throws_input_error([&] { read_gcode_text("G20\nG1 Y" + std::string(307, '9') + "\n"); },
                                          {"line 2", "finite"}));
  EXPECT_TRUE(testing::throws_input_error([&] { read_gcode_text("M83\nG1 E" + huge + "\nG1 E" + huge + "\n"); },
                                          {"line 3", "finite"}));
  EXPECT_TRUE(testing::throws_input_error([&] { read_gcode_text("G20\nG92 Z" + std::string(307, '9') + "\n"); },
                                          {"line 2", "G92"}));
  EXPECT_TRUE(testing::throws_input_error([] { read_gcode_text("G1 X1 F0." + std::string(322, '0') + "5\n"); },
                                          {"line 1", "feedrate F must be above 0"}));
  // Large but representable positions still read.
  EXPECT_NO_THROW(read_gcode_text("G91\nG1 X1" + std::string(300, '0') + "\nG1 X-1" + std::string(300, '0') + "\n"));
}

}  // namespace
}  // namespace nps
