// Tests of the host's line handling: comments stripped, Marlin's checksum, the send check's words.
#include <gtest/gtest.h>

#include <string>

#include "nonplanar_slicer/driver/gcode_line.hpp"

namespace nps::driver {
namespace {

TEST(GcodeLine, StripsSemicolonAndParenthesisCommentsAndOuterWhitespace) {
  EXPECT_EQ(strip_gcode_comment("  G1 X10 Y5 ; move\r\n"), "G1 X10 Y5");
  EXPECT_EQ(strip_gcode_comment("G1 (first) X1 (second)Y2"), "G1  X1 Y2");
  EXPECT_EQ(strip_gcode_comment("(a ; inside) M104 S200"), "M104 S200");
  EXPECT_EQ(strip_gcode_comment("G1\tX1"), "G1 X1");
  EXPECT_EQ(strip_gcode_comment(";LAYER_CHANGE"), "");
  EXPECT_EQ(strip_gcode_comment("   \r"), "");
  EXPECT_EQ(strip_gcode_comment("M117 unclosed (comment"), "M117 unclosed");
}

TEST(GcodeLine, ChecksumIsTheXorOfEveryByteBeforeTheStar) {
  // Worked by hand: 'N' ^ '1' ^ ' ' ^ 'G' ^ '2' ^ '8' = 0x4E ^ 0x31 ^ 0x20 ^ 0x47 ^ 0x32 ^ 0x38.
  EXPECT_EQ(gcode_checksum("N1 G28"), 0x4E ^ 0x31 ^ 0x20 ^ 0x47 ^ 0x32 ^ 0x38);
  EXPECT_EQ(gcode_checksum(""), 0);
  const std::string line = numbered_gcode_line(41, "G1 X10");
  const auto star = line.find('*');
  ASSERT_NE(star, std::string::npos) << line;
  EXPECT_EQ(line.substr(0, star), "N41 G1 X10");
  EXPECT_EQ(std::stoi(line.substr(star + 1)), gcode_checksum("N41 G1 X10"));
  EXPECT_EQ(line.find('\n'), std::string::npos) << "the caller adds the line feed";
}

TEST(GcodeLine, RefusesALineLongerThanMarlinTakesAndSaysByHowMuch) {
  const std::string command = "M117 " + std::string(120, 'a');
  const std::string problem = check_host_command(command, 96, 12);
  const std::size_t numbered = numbered_gcode_line(12, command).size();
  EXPECT_NE(problem.find("line is " + std::to_string(numbered) + " bytes"), std::string::npos) << problem;
  EXPECT_NE(problem.find("at most 96"), std::string::npos) << problem;
}

TEST(GcodeLine, LengthLimitCountsTheNumberAndChecksum) {
  // "N7 " + command + "*cs" is 3 + length + 1 + up to 3 bytes.
  const std::string fits = "G1 X" + std::string(80, '1');
  EXPECT_LE(numbered_gcode_line(7, fits).size(), 96u);
  EXPECT_EQ(check_host_command(fits, 96, 7), "");
  const std::string too_long_only_numbered = "G1 X" + std::string(90, '1');
  EXPECT_LE(too_long_only_numbered.size(), 96u);
  EXPECT_NE(check_host_command(too_long_only_numbered, 96, 7), "");
}

TEST(GcodeLine, RefusesNonAsciiAndControlBytesNamingByteAndColumn) {
  EXPECT_EQ(check_host_command("M117 Gr\xC3\xBC\xC3\x9F" "e"),
            "byte 0xC3 at column 8 is not printable ASCII (Marlin reads only bytes 0x20 to 0x7E)");
  EXPECT_NE(check_host_command("M117 a\x01" "b").find("byte 0x01 at column 7"), std::string::npos);
  EXPECT_NE(check_host_command("G1 X1*5").find("'*' at column 6"), std::string::npos);
  EXPECT_EQ(check_host_command("G1 X10 Y20 E0.5 F1800"), "");
}

TEST(GcodeLine, KnowsWhichCommandsRunLong) {
  for (const char* command : {"G28", "G28 X Y", "G29", "M109 S210", "M190 S60", "M400", "G4 P500", "M303 E0",
                              "M600", "g28"}) {
    EXPECT_TRUE(is_long_running_command(command)) << command;
  }
  for (const char* command : {"G1 X1", "G2", "M104 S200", "M1090", "G280", "G28.1", "M", "", "T0"}) {
    EXPECT_FALSE(is_long_running_command(command)) << command;
  }
}

}  // namespace
}  // namespace nps::driver
