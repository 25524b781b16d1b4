// The contract of `viren-cli segment --preset`: the task presets of SegmentPresets.h (air,
// lung-airway, cta) as ranges, --lower/--upper replacing one limit, the preset's id in the JSON
// line, and exit code 2 with the list of presets for an unknown one. The colon phantom's lumen
// (air, -1000 HU in 40 HU wall) is grown from a point of its centre curve.
#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <cstdio>
#include <string>
#include <vector>

#include "CliRunner.h"
#include "TestData.h"
#include "viren/io/Phantoms.h"

namespace {
using viren::test::CliResult;
using viren::test::runCli;

QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class SegmentPresetCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(viren::test::scratchDir("cli_segment_preset"));
    ct_ = new std::string((*dir_ / "colon.nrrd").string());
    ASSERT_EQ(runCli("phantom colon --size 64,64,48 -o " + *ct_).code, 0);
    viren::PhantomOptions o;
    o.kind = "colon";
    o.dimensions = {64, 64, 48};
    const std::vector<viren::Vec3> curve = viren::colonCentreCurve(o);
    const viren::Vec3 p = curve[curve.size() / 2];
    char text[96];
    std::snprintf(text, sizeof text, "%.3f,%.3f,%.3f", p[0], p[1], p[2]);
    seed_ = new std::string(text);
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete ct_;
    delete seed_;
  }
  static CliResult segment(const std::string& options) {
    return runCli("segment " + *ct_ + " --seed " + *seed_ + " " + options + " -o " +
                  (*dir_ / "lumen.seg.nrrd").string());
  }
  static std::filesystem::path* dir_;
  static std::string *ct_, *seed_;
};
std::filesystem::path* SegmentPresetCli::dir_ = nullptr;
std::string* SegmentPresetCli::ct_ = nullptr;
std::string* SegmentPresetCli::seed_ = nullptr;

TEST_F(SegmentPresetCli, PresetIsTheTablesRange) {
  const CliResult air = segment("--preset air");
  ASSERT_EQ(air.code, 0) << air.err;
  const QJsonObject a = json(air.out);
  EXPECT_EQ(a["preset"].toString(), "air");
  EXPECT_EQ(a["lower"].toDouble(), -1100);
  EXPECT_EQ(a["upper"].toDouble(), -700);
  EXPECT_GT(a["voxels"].toDouble(), 1000);
  // The same range spelled out grows the same region, and names no preset.
  const CliResult spelled = segment("--lower -1100 --upper -700");
  ASSERT_EQ(spelled.code, 0) << spelled.err;
  EXPECT_EQ(json(spelled.out)["voxels"].toDouble(), a["voxels"].toDouble());
  EXPECT_FALSE(json(spelled.out).contains("preset"));

  const CliResult lung = segment("--preset lung-airway");
  ASSERT_EQ(lung.code, 0) << lung.err;
  EXPECT_EQ(json(lung.out)["lower"].toDouble(), -1100);
  EXPECT_EQ(json(lung.out)["upper"].toDouble(), -930);
  // The narrower range leaves out the partial-volume rim at the wall.
  EXPECT_LT(json(lung.out)["voxels"].toDouble(), a["voxels"].toDouble());
}

TEST_F(SegmentPresetCli, LowerOrUpperReplacesOneLimit) {
  const CliResult wider = segment("--preset air --upper -500");
  ASSERT_EQ(wider.code, 0) << wider.err;
  const QJsonObject w = json(wider.out);
  EXPECT_EQ(w["preset"].toString(), "air");
  EXPECT_EQ(w["lower"].toDouble(), -1100);
  EXPECT_EQ(w["upper"].toDouble(), -500);
  const CliResult narrower = segment("--preset air --lower -1050");
  ASSERT_EQ(narrower.code, 0) << narrower.err;
  EXPECT_EQ(json(narrower.out)["lower"].toDouble(), -1050);
  EXPECT_EQ(json(narrower.out)["upper"].toDouble(), -700);
  EXPECT_GT(w["voxels"].toDouble(), json(narrower.out)["voxels"].toDouble());
}

TEST_F(SegmentPresetCli, CtaPresetDoesNotTakeAnAirSeed) {
  // The seed is in air (-1000 HU), outside cta's 150..600 HU: exit 2 with the reason.
  const CliResult r = segment("--preset cta");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "is outside the threshold range [150, 600]")) << r.err;
}

TEST_F(SegmentPresetCli, BadPresetExitsTwoListingThePresets) {
  const CliResult unknown = segment("--preset bone");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(has(unknown.err, "unknown --preset 'bone' (have: air, lung-airway, cta)"))
      << unknown.err;
  const CliResult withAuto = segment("--preset air --auto");
  EXPECT_EQ(withAuto.code, 2);
  EXPECT_TRUE(has(withAuto.err, "--auto computes the range itself")) << withAuto.err;
  // Without a preset the range stays required.
  const CliResult noRange = segment("--lower -1100");
  EXPECT_EQ(noRange.code, 2);
  EXPECT_TRUE(has(noRange.err, "upper")) << noRange.err;
}

TEST_F(SegmentPresetCli, UsageListsEveryPreset) {
  const CliResult r = runCli("segment --help");
  ASSERT_EQ(r.code, 0);
  EXPECT_TRUE(has(r.out, "--preset air|lung-airway|cta")) << r.out;
  EXPECT_TRUE(has(r.out, "air          -1100..-700 HU")) << r.out;
  EXPECT_TRUE(has(r.out, "lung-airway  -1100..-930 HU")) << r.out;
  EXPECT_TRUE(has(r.out, "cta          150..600 HU")) << r.out;
}

}  // namespace
