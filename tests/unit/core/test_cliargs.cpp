#include <gtest/gtest.h>

#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"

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
