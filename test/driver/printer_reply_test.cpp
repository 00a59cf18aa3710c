// Tests of parse_printer_reply on every spelling Marlin and its forks use.
#include <gtest/gtest.h>

#include "nonplanar_slicer/driver/printer_reply.hpp"

namespace nps::driver {
namespace {

TEST(PrinterReply, PlainOkIsAnAcknowledgementWithoutLine) {
  for (const char* line : {"ok", "ok\n", "ok\r\n", "  ok  "}) {
    const PrinterReply reply = parse_printer_reply(line);
    EXPECT_TRUE(reply.ok) << line;
    EXPECT_FALSE(reply.ok_line) << line;
    EXPECT_FALSE(reply.resend_line || reply.busy || reply.start || reply.halted || reply.error) << line;
  }
  EXPECT_FALSE(parse_printer_reply("okay").ok);
  EXPECT_FALSE(parse_printer_reply("echo:ok").ok);
}

TEST(PrinterReply, AdvancedOkGivesTheLastLineNumber) {
  const PrinterReply reply = parse_printer_reply("ok N41 P15 B3");
  EXPECT_TRUE(reply.ok);
  ASSERT_TRUE(reply.ok_line);
  EXPECT_EQ(*reply.ok_line, 41u);
  EXPECT_FALSE(reply.temperatures) << "B3 is buffer room, not a bed temperature";
  const PrinterReply unnumbered = parse_printer_reply("ok P15 B3");
  EXPECT_TRUE(unnumbered.ok);
  EXPECT_FALSE(unnumbered.ok_line);
}

TEST(PrinterReply, UnderstandsEveryResendSpelling) {
  for (const char* line : {"Resend: 42", "Resend:42", "resend 42", "rs 42", "rs N42", "Resend: N42",
                           "Resend: 42\r\n", "RESEND: 42"}) {
    const PrinterReply reply = parse_printer_reply(line);
    ASSERT_TRUE(reply.resend_line) << line;
    EXPECT_EQ(*reply.resend_line, 42u) << line;
    EXPECT_FALSE(reply.ok) << line;
  }
  EXPECT_FALSE(parse_printer_reply("rsomething 4").resend_line);
  EXPECT_FALSE(parse_printer_reply("Resend: soon").resend_line);
}

TEST(PrinterReply, ErrorsKeepTheirTextAndAreNotResends) {
  const PrinterReply checksum = parse_printer_reply("Error:checksum mismatch, Last Line: 41");
  ASSERT_TRUE(checksum.error);
  EXPECT_EQ(*checksum.error, "checksum mismatch, Last Line: 41");
  EXPECT_FALSE(checksum.resend_line);
  EXPECT_FALSE(checksum.halted);
  EXPECT_EQ(*parse_printer_reply("Error:Line Number is not Last Line Number+1, Last Line: 41").error,
            "Line Number is not Last Line Number+1, Last Line: 41");
  EXPECT_EQ(*parse_printer_reply("Error:No Checksum with line number, Last Line: 41").error,
            "No Checksum with line number, Last Line: 41");
}

TEST(PrinterReply, HaltIsNotAnOrdinaryError) {
  for (const char* line : {"Error:Printer halted. kill() called!", "!! kill() called", "Error:Printer halted",
                           "Error:Printer stopped due to errors. Fix the error and use M999 to restart."}) {
    const PrinterReply reply = parse_printer_reply(line);
    EXPECT_TRUE(reply.halted) << line;
    EXPECT_FALSE(reply.error) << line;
  }
}

TEST(PrinterReply, BusyInBothSpellingsIsAKeepAlive) {
  for (const char* line : {"echo:busy: processing", "busy: paused for user", "echo:busy: paused for input",
                           "echo:busy:processing"}) {
    EXPECT_TRUE(parse_printer_reply(line).busy) << line;
    EXPECT_FALSE(parse_printer_reply(line).ok) << line;
  }
}

TEST(PrinterReply, StartAndEchoLines) {
  EXPECT_TRUE(parse_printer_reply("start").start);
  EXPECT_TRUE(parse_printer_reply("start\r\n").start);
  EXPECT_FALSE(parse_printer_reply("started").start);
  const PrinterReply echo = parse_printer_reply("echo:Marlin virtual printer");
  ASSERT_TRUE(echo.echo);
  EXPECT_EQ(*echo.echo, "Marlin virtual printer");
  EXPECT_FALSE(echo.ok || echo.busy || echo.start || echo.temperatures);
  EXPECT_FALSE(parse_printer_reply("echo:Unknown command: \"X1\"").temperatures);
}

TEST(PrinterReply, TemperatureReportWithTargetsAndPowers) {
  const PrinterReply reply = parse_printer_reply("T:150.2 /210.0 B:59.0 /60.0 @:64 B@:0");
  EXPECT_FALSE(reply.ok);
  ASSERT_TRUE(reply.temperatures);
  const Temperatures& t = *reply.temperatures;
  EXPECT_DOUBLE_EQ(t.hotend, 150.2);
  EXPECT_DOUBLE_EQ(t.hotend_target, 210.0);
  EXPECT_TRUE(t.has_hotend_target);
  EXPECT_TRUE(t.has_bed);
  EXPECT_DOUBLE_EQ(t.bed, 59.0);
  EXPECT_DOUBLE_EQ(t.bed_target, 60.0);
  EXPECT_TRUE(t.has_bed_target);
}

TEST(PrinterReply, TemperatureWhileWaitingHasNoTargetAndNoBed) {
  const PrinterReply reply = parse_printer_reply(" T:150.2 E:0 W:?");
  ASSERT_TRUE(reply.temperatures);
  EXPECT_DOUBLE_EQ(reply.temperatures->hotend, 150.2);
  EXPECT_FALSE(reply.temperatures->has_hotend_target);
  EXPECT_FALSE(reply.temperatures->has_bed);
}

TEST(PrinterReply, OkWithTemperaturesIsBoth) {
  const PrinterReply reply = parse_printer_reply("ok T:210.0 /210.0 B:60.0 /60.0 @:0 B@:0");
  EXPECT_TRUE(reply.ok);
  EXPECT_FALSE(reply.ok_line);
  ASSERT_TRUE(reply.temperatures);
  EXPECT_DOUBLE_EQ(reply.temperatures->hotend, 210.0);
  EXPECT_DOUBLE_EQ(reply.temperatures->bed_target, 60.0);
}

TEST(PrinterReply, TemperatureWithoutSpaceBeforeTargetAndSeveralExtruders) {
  const PrinterReply reply = parse_printer_reply("T:200.5/205.0 B:40 T0:200.5 /205.0 T1:25.0 /0.0");
  ASSERT_TRUE(reply.temperatures);
  EXPECT_DOUBLE_EQ(reply.temperatures->hotend, 200.5);
  EXPECT_DOUBLE_EQ(reply.temperatures->hotend_target, 205.0);
  EXPECT_DOUBLE_EQ(reply.temperatures->bed, 40.0);
  EXPECT_FALSE(reply.temperatures->has_bed_target);
}

TEST(PrinterReply, OtherLinesMeanNothing) {
  const PrinterReply reply = parse_printer_reply("X:10.00 Y:20.00 Z:0.30 E:1.00 Count X:800 Y:1600 Z:120");
  EXPECT_FALSE(reply.ok || reply.busy || reply.start || reply.halted || reply.error || reply.resend_line ||
               reply.temperatures);
  EXPECT_FALSE(parse_printer_reply("").ok);
}

}  // namespace
}  // namespace nps::driver
