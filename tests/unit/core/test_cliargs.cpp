#include <gtest/gtest.h>

#include <sstream>

#include "viren/core/CliArgs.h"
#include "viren/core/CliCommand.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"

using namespace viren;

TEST(CliArgs, ParsesOptionsFlagsAndPositionals) {
  CliArgs a({"in.nrrd", "--seed", "1,2,3", "--seed=-4.5,5,6e1", "-o", "out.nrrd", "--fill-holes",
             "--lower", "-900"},
            {"seed", "out", "lower"}, {"fill-holes"}, {{"-o", "out"}});
  EXPECT_EQ(a.positional(), std::vector<std::string>{"in.nrrd"});
  ASSERT_EQ(a.values("seed").size(), 2u);
  const Vec3 s = CliArgs::parseVec3(a.values("seed")[1], "--seed");
  EXPECT_DOUBLE_EQ(s[0], -4.5);
  EXPECT_DOUBLE_EQ(s[2], 60);
  EXPECT_EQ(a.required("out"), "out.nrrd");
  EXPECT_TRUE(a.flag("fill-holes"));
  EXPECT_DOUBLE_EQ(a.requiredNumber("lower"), -900);
  EXPECT_DOUBLE_EQ(a.number("upper", 7), 7);
}

TEST(CliArgs, Errors) {
  EXPECT_THROW(CliArgs({"--bogus"}, {"out"}), Error);
  EXPECT_THROW(CliArgs({"--out"}, {"out"}), Error);
  EXPECT_THROW(CliArgs({"--flag=1"}, {}, {"flag"}), Error);
  CliArgs a({"--n", "abc", "--k", "1.5"}, {"n", "k"});
  EXPECT_THROW(a.requiredNumber("n"), Error);
  EXPECT_THROW(a.integer("k", 0), Error);
  EXPECT_THROW(a.required("missing"), Error);
  EXPECT_THROW(CliArgs::parseVec3("1,2", "--seed"), Error);
  EXPECT_THROW(CliArgs::parseVec3("1,2,nan", "--seed"), Error);
  EXPECT_THROW(a.requirePositional(1, 1, "one input file"), Error);
}

TEST(CliArgs, NonFiniteNumbersAreRefusedNamingTheOption) {
  auto message = [](const std::string& text) {
    try {
      CliArgs::parseNumber(text, "--speed");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("nan"), "--speed: 'nan' is not a number (NaN is not accepted)");
  EXPECT_EQ(message("-NaN"), "--speed: '-NaN' is not a number (NaN is not accepted)");
  EXPECT_EQ(message("inf"), "--speed: 'inf' is not a finite number (infinity is not accepted)");
  EXPECT_EQ(message("-infinity"),
            "--speed: '-infinity' is not a finite number (infinity is not accepted)");
  EXPECT_EQ(message("1e999"), "--speed: '1e999' is too large to represent (above about 1.8e308)");
  EXPECT_NE(message("1e-999").find("too small"), std::string::npos);
  EXPECT_EQ(message(" 5"), "--speed: ' 5' is not a number");
  EXPECT_EQ(message("5mm"), "--speed: '5mm' is not a number");
  EXPECT_EQ(message(""), "--speed: '' is not a number");
  EXPECT_DOUBLE_EQ(CliArgs::parseNumber("1e-300", "--speed"), 1e-300);
  EXPECT_DOUBLE_EQ(CliArgs::parseNumber("-0.5", "--speed"), -0.5);
  // The option's number() and a triple name it too.
  CliArgs a({"--fov", "inf"}, {"fov"});
  try {
    a.number("fov", 100);
    ADD_FAILURE() << "inf accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--fov: 'inf'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CliArgs::parseVec3("1,inf,3", "--crosshair"), Error);
  EXPECT_THROW(a.integer("fov", 0), Error);
}

TEST(CliArgs, SizesAreStrict) {
  EXPECT_EQ(CliArgs::parseSize("512x384", "--size", 2, 'x', 16, 8192),
            (std::vector<std::int64_t>{512, 384}));
  EXPECT_EQ(CliArgs::parseSize("128,128,96", "--size", 3, ',', 2, 2048),
            (std::vector<std::int64_t>{128, 128, 96}));
  EXPECT_EQ(CliArgs::parseSize("0064x064", "--size", 2, 'x', 16, 8192),
            (std::vector<std::int64_t>{64, 64}));
  auto message = [](const std::string& text) {
    try {
      CliArgs::parseSize(text, "--size", 2, 'x', 16, 8192);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("64x64junk"),
            "--size: '64x64junk' is not 2 whole numbers joined by 'x', e.g. 256x256");
  for (const char* bad : {"64x", "x64", "64", "64x64x64", "64.0x64", "+64x64", "-64x64", " 64x64",
                          "64x64 ", "64X64", "1e2x64", "", "x", "64xx64"})
    EXPECT_NE(message(bad).find("is not 2 whole numbers"), std::string::npos) << bad;
  EXPECT_EQ(message("8x64"), "--size: 8 (in '8x64') is outside 16..8192");
  EXPECT_EQ(
      message("64x99999999999999999999999"),
      "--size: 99999999999999999999999 (in '64x99999999999999999999999') is outside 16..8192");
}

TEST(CliArgs, ReadWarningsArePrintedOnePerLineWithTheCommand) {
  ModuleContext modules;
  Progress progress;
  std::ostringstream out, err;
  CliContext ctx{out, err, modules, progress, "info"};
  Volume v;
  printReadWarnings(ctx, v);
  EXPECT_EQ(err.str(), "");
  v.metadata().extra["warning"] =
      "spacing of axis 0 unknown (nan): taken as 1 mm; no 'endian' field: assumed little";
  printReadWarnings(ctx, v);
  EXPECT_EQ(err.str(),
            "viren-cli info: warning: spacing of axis 0 unknown (nan): taken as 1 mm\n"
            "viren-cli info: warning: no 'endian' field: assumed little\n");
  EXPECT_EQ(out.str(), "");
  // No reader for the file: readInputVolume throws like readVolume.
  EXPECT_THROW(readInputVolume(ctx, "/nonexistent/x.nrrd", progress.range()), Error);
}
