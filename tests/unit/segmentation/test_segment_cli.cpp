// `viren-cli segment`: the command-line contract (JSON summary, mask geometry and seg.nrrd keys,
// NIfTI output, --auto, --preset from SegmentPresets.h's table) and exit code 2 for seeds outside
// the volume or the range.
#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "CliRunner.h"
#include "SegTestHelpers.h"
#include "TestData.h"
#include "viren/io/NiftiFormat.h"
#include "viren/io/NrrdFormat.h"
#include "viren/seg/LabelMapIO.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/SegmentPresets.h"

using namespace viren;
using namespace viren::segtest;

namespace {
using viren::test::cliPath;
using viren::test::runCli;
QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

std::string vec(const Vec3& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f", v[0], v[1], v[2]);
  return buf;
}

/// The airway phantom on an oblique anisotropic grid, written as NRRD once per test.
struct CliPhantom {
  std::filesystem::path dir;
  std::string input;
  Phantom p;
};
CliPhantom writePhantom(const std::string& name) {
  ImageGeometry g = testGrid(70, 64, 80, {0.9, 0.75, 1.4}, {0, 0, 0});
  g.direction = obliqueDirection(25);
  const Vec3 c = g.worldCenter();
  for (int r = 0; r < 3; ++r) g.origin[r] -= c[r];
  CliPhantom cp{viren::test::scratchDir(name), {}, airwayPhantom(40, 5, &g)};
  cp.input = (cp.dir / "airway.nrrd").string();
  io::NrrdWriter().write(cp.p.image, cp.input, nullProgress().range());
  return cp;
}
}  // namespace

TEST(SegmentCli, GrowsPhantomWritesSegNrrdAndJson) {
  const CliPhantom cp = writePhantom("seg_cli_nrrd");
  const std::string out = (cp.dir / "mask.seg.nrrd").string();
  const viren::test::CliResult r = runCli("segment " + cp.input + " --seed " + vec(cp.p.seed) +
                                          " --lower -1100 --upper -480 --name trachea -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = json(r.out);
  ASSERT_TRUE(j.contains("voxels")) << r.out;
  EXPECT_NEAR(j["lower"].toDouble(), -1100, 1e-9);
  EXPECT_NEAR(j["upper"].toDouble(), -480, 1e-9);
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one line: " << r.out;
  const auto [mask, infos] = seg::loadLabelMap(out);
  EXPECT_TRUE(mask.geometry().approxEquals(cp.p.image.geometry(), 1e-9));
  EXPECT_EQ(static_cast<double>(seg::countVoxels(mask)), j["voxels"].toDouble());
  EXPECT_NEAR(seg::volumeMl(mask), j["volume_ml"].toDouble(), 1e-9);
  EXPECT_GE(seg::dice(mask, cp.p.truth), 0.95);
  ASSERT_EQ(infos.size(), 1u);
  EXPECT_EQ(infos[0].name, "trachea");
  const Volume raw = io::NrrdReader().read(out, nullProgress().range());
  EXPECT_EQ(raw.metadata().extra.at("Segmentation_MasterRepresentation"), "Binary labelmap");
  EXPECT_EQ(raw.metadata().extra.at("Segment0_LabelValue"), "1");
}

TEST(SegmentCli, NiftiOutputAutoModeAndOptions) {
  const CliPhantom cp = writePhantom("seg_cli_nii");
  const std::string nii = (cp.dir / "mask.nii.gz").string();
  viren::test::CliResult r =
      runCli("segment " + cp.input + " --seed " + vec(cp.p.seed) +
             " --lower=-1100 --upper=-480 --connectivity 26 --fill-holes --max-distance 30 "
             "-o " +
             nii);
  ASSERT_EQ(r.code, 0) << r.err;
  const Volume m = io::NiftiReader().read(nii, nullProgress().range());
  EXPECT_TRUE(m.geometry().approxEquals(cp.p.image.geometry(), 1e-5));
  EXPECT_EQ(m.scalarType(), ScalarType::UInt8);
  const double voxels = json(r.out)["voxels"].toDouble();
  EXPECT_GT(voxels, 1000);
  // Every mask voxel lies within 30 mm of the seed.
  const ImageGeometry& g = m.geometry();
  const auto* p = m.dataAs<std::uint8_t>();
  const Vec3 seedCentre = g.indexToWorld({double(g.worldToNearestIndex(cp.p.seed)[0]),
                                          double(g.worldToNearestIndex(cp.p.seed)[1]),
                                          double(g.worldToNearestIndex(cp.p.seed)[2])});
  std::int64_t n = 0;
  for (std::int64_t k = 0; k < g.dimensions[2]; ++k)
    for (std::int64_t jj = 0; jj < g.dimensions[1]; ++jj)
      for (std::int64_t i = 0; i < g.dimensions[0]; ++i, ++n)
        if (p[n]) {
          ASSERT_LE(dist(g.indexToWorld({double(i), double(jj), double(k)}), seedCentre),
                    30.0 + 1e-6);
        }

  const std::string autoOut = (cp.dir / "auto.nrrd").string();
  r = runCli("segment " + cp.input + " --seed " + vec(cp.p.seed) +
             " --auto --multiplier 3 --iterations 2 -o " + autoOut);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = json(r.out);
  EXPECT_EQ(j["mode"].toString(), "confidence");
  EXPECT_LT(j["lower"].toDouble(), -1000);
  EXPECT_LT(j["upper"].toDouble(), -600);
  EXPECT_GT(j["voxels"].toDouble(), 1000);
}

TEST(SegmentCli, BadSeedsAndArgumentsExitTwo) {
  const CliPhantom cp = writePhantom("seg_cli_bad");
  const std::string out = (cp.dir / "m.nrrd").string();
  const std::string in = cp.input;
  // Seed outside the volume.
  viren::test::CliResult r =
      runCli("segment " + in + " --seed 500,0,0 --lower -1100 --upper -480 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("outside the volume"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("seed 1"), std::string::npos) << r.err;
  // Seed in soft tissue: outside the range, the message names value and range.
  r = runCli("segment " + in + " --seed " + vec(cp.p.seed) +
             " --seed 20,20,40 --lower -1100 --upper -480 -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("seed 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("outside the threshold range"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // Missing or bad arguments.
  EXPECT_EQ(runCli("segment " + in + " --seed 0,0,40 --lower -1100 -o " + out).code, 2);
  EXPECT_EQ(runCli("segment " + in + " --lower -1100 --upper -480 -o " + out).code, 2);
  EXPECT_EQ(runCli("segment " + in + " --seed 0,0 --lower -1100 --upper -480 -o " + out).code, 2);
  EXPECT_EQ(runCli("segment " + in + " --seed 0,0,40 --lower -1100 --upper -480").code, 2);
  EXPECT_EQ(runCli("segment " + in +
                   " --seed 0,0,40 --lower -1100 --upper -480 --connectivity 8 -o " + out)
                .code,
            2);
  EXPECT_EQ(runCli("segment " + in + " --seed 0,0,40 --auto --lower -1100 -o " + out).code, 2);
  r = runCli("segment " + in + " --seed 0,0,40 --lower -1100 --upper -480 -o " +
             (cp.dir / "m.xyz").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("output format"), std::string::npos) << r.err;
  EXPECT_EQ(runCli("segment " + (cp.dir / "missing.nrrd").string() +
                   " --seed 0,0,40 --lower -1100 --upper -480 -o " + out)
                .code,
            2);
  // Help and the module list.
  r = runCli("segment --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--max-distance"), std::string::npos);
  r = runCli("modules");
  EXPECT_NE(r.out.find("segmentation 0.1.0  running"), std::string::npos) << r.out;
}

// Each preset is its table range: the same exit code and region as the range spelled out, the
// range and the preset's id in the JSON line (cta's 150..600 HU does not take the air seed).
TEST(SegmentCli, PresetIsThePaneTablesRange) {
  const CliPhantom cp = writePhantom("seg_cli_preset");
  const std::string out = (cp.dir / "m.seg.nrrd").string();
  const std::string head = "segment " + cp.input + " --seed " + vec(cp.p.seed) + " ";
  ASSERT_EQ(seg::thresholdPresets().size(), 3u);
  for (const seg::ThresholdPreset& p : seg::thresholdPresets()) {
    char range[96];
    std::snprintf(range, sizeof range, "--lower %g --upper %g", p.lower, p.upper);
    const viren::test::CliResult named = runCli(head + "--preset " + p.id + " -o " + out);
    const viren::test::CliResult spelled = runCli(head + range + " -o " + out);
    EXPECT_EQ(named.code, spelled.code) << p.id << ": " << named.err;
    if (named.code != 0) {
      EXPECT_NE(named.err.find("outside the threshold range"), std::string::npos) << named.err;
      continue;
    }
    const QJsonObject j = json(named.out);
    EXPECT_EQ(j["preset"].toString(), p.id);
    EXPECT_EQ(j["lower"].toDouble(), p.lower);
    EXPECT_EQ(j["upper"].toDouble(), p.upper);
    EXPECT_GT(j["voxels"].toDouble(), 1000) << p.id;
    EXPECT_EQ(j["voxels"].toDouble(), json(spelled.out)["voxels"].toDouble()) << p.id;
    EXPECT_FALSE(json(spelled.out).contains("preset"));
  }
  // The air seed is in both air presets' ranges and outside cta's.
  EXPECT_EQ(runCli(head + "--preset air -o " + out).code, 0);
  EXPECT_EQ(runCli(head + "--preset lung-airway -o " + out).code, 0);
  EXPECT_EQ(runCli(head + "--preset cta -o " + out).code, 2);
}

TEST(SegmentCli, PresetLimitReplacedByLowerOrUpper) {
  const CliPhantom cp = writePhantom("seg_cli_preset_limits");
  const std::string out = (cp.dir / "m.seg.nrrd").string();
  const std::string head = "segment " + cp.input + " --seed " + vec(cp.p.seed) + " ";
  const seg::ThresholdPreset* air = seg::presetById("air");
  ASSERT_NE(air, nullptr);
  const viren::test::CliResult upper = runCli(head + "--preset air --upper -480 -o " + out);
  ASSERT_EQ(upper.code, 0) << upper.err;
  EXPECT_EQ(json(upper.out)["lower"].toDouble(), air->lower);
  EXPECT_EQ(json(upper.out)["upper"].toDouble(), -480);
  EXPECT_EQ(json(upper.out)["preset"].toString(), "air");
  const viren::test::CliResult spelled =
      runCli(head + "--lower " + std::to_string(air->lower) + " --upper -480 -o " + out);
  ASSERT_EQ(spelled.code, 0) << spelled.err;
  EXPECT_EQ(json(upper.out)["voxels"].toDouble(), json(spelled.out)["voxels"].toDouble());
  const viren::test::CliResult lower = runCli(head + "--preset air --lower -1050 -o " + out);
  ASSERT_EQ(lower.code, 0) << lower.err;
  EXPECT_EQ(json(lower.out)["lower"].toDouble(), -1050);
  EXPECT_EQ(json(lower.out)["upper"].toDouble(), air->upper);
}

TEST(SegmentCli, BadPresetExitsTwoListingThePresets) {
  const CliPhantom cp = writePhantom("seg_cli_preset_bad");
  const std::string out = (cp.dir / "m.seg.nrrd").string();
  const std::string head = "segment " + cp.input + " --seed " + vec(cp.p.seed) + " ";
  EXPECT_EQ(seg::presetById("bone"), nullptr);
  EXPECT_EQ(seg::presetIdList(), "air, lung-airway, cta");
  viren::test::CliResult r = runCli(head + "--preset bone -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown --preset 'bone' (have: " + seg::presetIdList() + ")"),
            std::string::npos)
      << r.err;
  r = runCli(head + "--preset air --auto -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--auto computes the range itself"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  // The usage lists every preset of the table with its range.
  r = runCli("segment --help");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--preset air|lung-airway|cta"), std::string::npos) << r.out;
  for (const seg::ThresholdPreset& p : seg::thresholdPresets()) {
    char line[96];
    std::snprintf(line, sizeof line, "%-12s %g..%g HU", p.id, p.lower, p.upper);
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
}
