// `viren-cli enhance` contract: filter chains, --list, exit code 2 with a reason for bad input.
// Runs the built binary (build viren-cli and the plugins first).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "CliRunner.h"
#include "EnhanceTestUtil.h"
#include "TestData.h"
#include "viren/enhance/Filters.h"
#include "viren/io/NrrdFormat.h"

using namespace viren;

namespace {
using viren::test::cliPath;
using viren::test::runCli;
class EnhanceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(std::filesystem::exists(cliPath())) << cliPath() << " is not built";
    dir_ = viren::test::scratchDir("enhance_cli");
    PhantomOptions o;
    o.kind = "head";
    o.dimensions = {40, 48, 20};
    o.spacing = {3.5, 3.5, 7};
    o.oblique = true;
    phantom_ = makePhantom(o);
    in_ = (dir_ / "in.nrrd").string();
    io::NrrdWriter().write(phantom_, in_, nullProgress().range());
  }
  std::filesystem::path dir_;
  Volume phantom_;
  std::string in_;
};
}  // namespace

TEST_F(EnhanceCli, AppliesTheChainInOrderAndWritesTheSameVoxelsAsTheLibrary) {
  const std::string out = (dir_ / "out.nrrd").string();
  const viren::test::CliResult r =
      runCli("enhance " + in_ +
             " --filter median:radius=1 --filter gaussian3d:sigma_mm=4 "
             "--filter=diffusion3d:iterations=2,kappa_hu=30 -o " +
             out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("median radius=1; gaussian3d sigma_mm=4; diffusion3d iterations=2"),
            std::string::npos)
      << r.err;
  const Volume got = io::NrrdReader().read(out, nullProgress().range());
  const Volume in = io::NrrdReader().read(in_, nullProgress().range());
  const Volume expected =
      enhance::applyFilters(in, {enhance::parseFilterStep("median:radius=1"),
                                 enhance::parseFilterStep("gaussian3d:sigma_mm=4"),
                                 enhance::parseFilterStep("diffusion3d:iterations=2,kappa_hu=30")});
  ASSERT_EQ(got.scalarType(), ScalarType::Int16);
  EXPECT_TRUE(got.geometry().approxEquals(phantom_.geometry(), 1e-6));
  ASSERT_EQ(got.byteSize(), expected.byteSize());
  EXPECT_EQ(std::memcmp(got.data(), expected.data(), got.byteSize()), 0);
  // Short option aliases and another output format.
  const std::string out2 = (dir_ / "out2.nii.gz").string();
  ASSERT_EQ(runCli("enhance " + in_ + " -f gaussian3d:sigma_mm=4 -f median -o " + out2).code, 0);
}

TEST_F(EnhanceCli, ListShowsEveryFilterWithParametersAndRanges) {
  const viren::test::CliResult r = runCli("enhance --list");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& f : enhance::filterSpecs()) {
    EXPECT_NE(r.out.find(f.name + " ("), std::string::npos) << f.name;
    for (const auto& p : f.params) EXPECT_NE(r.out.find(p.name + "="), std::string::npos) << p.name;
  }
  EXPECT_NE(r.out.find("radius=1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[1..10 voxels, integer]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[0.1..10 mm]"), std::string::npos) << r.out;
  EXPECT_NE(runCli("enhance --help").out.find("--filter NAME[:PARAM=VALUE"), std::string::npos);
  EXPECT_NE(runCli("--help").out.find("enhance"), std::string::npos);
}

TEST_F(EnhanceCli, BadFiltersAndParametersExitTwoWithTheReason) {
  const std::string out = (dir_ / "bad.nrrd").string();
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases{
      {"--filter sharpen", "unknown filter 'sharpen' (filters: median, gaussian"},
      {"--filter median:radius=99", "radius = 99 is outside 1..10"},
      {"--filter median:size=3", "unknown parameter 'size' for filter median (parameters: radius)"},
      {"--filter median:radius", "expected PARAM=VALUE"},
      {"--filter median:radius=two", "is not a number"},
      {"--filter nlmeans:template_size=6", "must be odd"},
      {"--filter diffusion3d:time_step=9", "stable limit"},
      {"", "no --filter given"},
  };
  for (const auto& c : cases) {
    const viren::test::CliResult r = runCli("enhance " + in_ + " " + c.args + " -o " + out);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  viren::test::CliResult r = runCli("enhance " + in_ + " --filter median");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  r = runCli("enhance " + in_ + " --filter median -o " + (dir_ / "x.xyz").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("output format"), std::string::npos) << r.err;
  r = runCli("enhance " + (dir_ / "missing.nrrd").string() + " --filter median -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  r = runCli("enhance --filter median -o " + out);
  EXPECT_EQ(r.code, 2);
  r = runCli("enhance " + in_ + " --frobnicate");
  EXPECT_EQ(r.code, 2);
}
