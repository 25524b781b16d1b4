// The contract of `viren-cli coverage` (issue 16): the JSON fields, the patches' areas adding up
// to the unseen area, a fold's far side that only the backward flight shows, the --map mesh with
// its per-triangle "seen" array, and exit code 2 with a reason for a missing or malformed path,
// bad options and an output that is an input.
#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkPolyData.h>

#include "CliRunner.h"
#include "RawNrrd.h"
#include "TestData.h"
#include "viren/surface/Surface.h"

namespace {
using viren::test::runCli;

QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

class CoverageCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = viren::test::scratchDir("cli_coverage");
    mask_ = file("tube.nrrd");
    // A tube of radius 9 mm along world z (|z| <= 20) with an annular fold at z = 0 reaching in
    // to 4 mm of the axis, on an anisotropic grid whose axes are mirrored (i runs to -x).
    viren::test::TestGrid g;
    g.nx = 26, g.ny = 24, g.nz = 48;
    g.spacing = {0.8, 0.9, 1.0};
    g.dir = {-1, 0, 0, 0, 1, 0, 0, 0, 1};
    g.origin = {10.0, -10.35, -23.5};
    std::vector<unsigned char> v(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const auto w = g.world(i, j, k);
          const double r = std::hypot(w[0], w[1]);
          const bool fold = std::abs(w[2]) <= 1.5 && r >= 4;
          v[i + g.nx * (j + static_cast<std::size_t>(g.ny) * k)] =
              r <= 9 && std::abs(w[2]) <= 20 && !fold ? 1 : 0;
        }
    viren::test::writeRawNrrdU8(mask_, g, v);
    std::ofstream(file("tube.path.json")) << "{\"points_mm\": [[0,0,-17],[0,0,0],[0,0,17]]}";
    path_ = file("tube.path.json");
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  QJsonObject run(const std::string& options, const std::string& out) {
    const auto r =
        runCli("coverage " + mask_ + " --path " + path_ + " --size 64 " + options + " -o " + out);
    EXPECT_EQ(r.code, 0) << r.err;
    const QJsonObject line = json(r.out);
    EXPECT_EQ(line["output"].toString().toStdString(), out);
    return json(readFile(out));
  }

  std::filesystem::path dir_;
  std::string mask_, path_;
};

}  // namespace

TEST_F(CoverageCli, JsonHoldsTheContractAndPatchesAddUpToTheUnseenArea) {
  const std::string out = file("both.json");
  const QJsonObject c = run("--directions both --fov 90 --step-mm 1", out);
  for (const char* key : {"wall_area_mm2", "seen_area_mm2", "seen_percent", "patches", "review"})
    ASSERT_TRUE(c.contains(key)) << key;
  const double wall = c["wall_area_mm2"].toDouble(), seen = c["seen_area_mm2"].toDouble();
  // The tube's wall (2 pi 9 x 40 = 2262 mm2), its end caps (2 x 254) and the fold's two faces
  // (2 x 204) and inner rim (38): about 3200 mm2 (smoothing takes a little off).
  EXPECT_GT(wall, 2800);
  EXPECT_LT(wall, 3600);
  EXPECT_NEAR(c["seen_percent"].toDouble(), 100 * seen / wall, 1e-9);
  EXPECT_GT(c["seen_percent"].toDouble(), 97);
  const QJsonArray patches = c["patches"].toArray();
  double sum = 0, previous = 1e300;
  for (const QJsonValue& pv : patches) {
    const QJsonObject p = pv.toObject();
    const double area = p["area_mm2"].toDouble();
    EXPECT_LE(area, previous);
    previous = area;
    sum += area;
    ASSERT_EQ(p["centroid_mm"].toArray().size(), 3);
    const QJsonObject view = p["view"].toObject();
    ASSERT_EQ(view["position_mm"].toArray().size(), 3);
    const QJsonArray d = view["direction"].toArray();
    ASSERT_EQ(d.size(), 3);
    EXPECT_NEAR(std::hypot(d[0].toDouble(), d[1].toDouble(), d[2].toDouble()), 1, 1e-9);
  }
  EXPECT_NEAR(sum, wall - seen, 1e-6 * wall);
  const QJsonObject review = c["review"].toObject();
  for (const char* key : {"seen_percent", "patches_visited", "reading_time_s",
                          "reading_speed_mm_per_s", "dwell_s_per_patch"})
    ASSERT_TRUE(review.contains(key)) << key;
  EXPECT_GE(review["seen_percent"].toDouble(), c["seen_percent"].toDouble());
  // Two flights of 34 mm at 15 mm/s and 3 s per visited patch.
  EXPECT_NEAR(review["reading_time_s"].toDouble(),
              2 * 34 / 15.0 + 3 * review["patches_visited"].toDouble(), 1e-6);
  EXPECT_EQ(c["options"].toObject()["directions"].toString(), "both");
}

TEST_F(CoverageCli, ForwardMissesWhatBackwardShowsAndTheMapHoldsTheSeenArray) {
  const QJsonObject fwd = run("--directions forward", file("fwd.json"));
  const QJsonObject bwd = run("--directions backward", file("bwd.json"));
  const std::string map = file("both.vtp");
  const QJsonObject both = run("--map " + map, file("both.json"));
  EXPECT_LT(fwd["seen_percent"].toDouble(), both["seen_percent"].toDouble() - 5);
  EXPECT_LT(bwd["seen_percent"].toDouble(), both["seen_percent"].toDouble() - 5);
  EXPECT_EQ(both["options"].toObject()["directions"].toString(), "both");  // the default
  // The forward flight's largest patches lie beyond the fold (z > 0) or at the start cap; one of
  // them holds the fold's far side (centroid near z = 1.5, on the axis).
  bool farSide = false;
  for (const QJsonValue& pv : fwd["patches"].toArray()) {
    const QJsonArray c = pv.toObject()["centroid_mm"].toArray();
    if (pv.toObject()["area_mm2"].toDouble() > 100 && c[2].toDouble() > 0 && c[2].toDouble() < 8 &&
        std::hypot(c[0].toDouble(), c[1].toDouble()) < 2)
      farSide = true;
  }
  EXPECT_TRUE(farSide) << readFile(file("fwd.json"));

  const auto mesh = viren::surface::readSurface(map);
  ASSERT_NE(mesh, nullptr);
  vtkDataArray* seen = mesh->GetCellData()->GetArray("seen");
  ASSERT_NE(seen, nullptr);
  ASSERT_EQ(seen->GetNumberOfTuples(), mesh->GetNumberOfCells());
  int ones = 0;
  for (vtkIdType i = 0; i < seen->GetNumberOfTuples(); ++i) {
    const double v = seen->GetTuple1(i);
    ASSERT_TRUE(v == 0 || v == 1);
    ones += v == 1;
  }
  const double fraction = static_cast<double>(ones) / static_cast<double>(mesh->GetNumberOfCells());
  EXPECT_NEAR(100 * fraction, both["seen_percent"].toDouble(), 5);
}

TEST_F(CoverageCli, BadInputExitsTwoWithAReason) {
  const std::string out = file("bad.json");
  auto expectRefused = [&](const std::string& args, const std::string& reason) {
    std::filesystem::remove(out);
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  };
  const std::string base = "coverage " + mask_ + " --path ";
  expectRefused(base + file("missing.json") + " -o " + out, "missing.json");
  std::ofstream(file("broken.json")) << "{\"points_mm\": [[1,2,3],";
  expectRefused(base + file("broken.json") + " -o " + out, "broken.json");
  std::ofstream(file("one.json")) << "{\"points_mm\": [[1,2,3]]}";
  expectRefused(base + file("one.json") + " -o " + out, "point");
  // A path of another study (outside the mask's grid), and one beside the object in its grid.
  std::ofstream(file("elsewhere.json")) << "{\"points_mm\": [[9000, 0, 0], [9010, 0, 0]]}";
  expectRefused(base + file("elsewhere.json") + " -o " + out, "outside the volume");
  std::ofstream(file("beside.json")) << "{\"points_mm\": [[0,0,-17],[9.5,0,5],[0,0,17]]}";
  expectRefused(base + file("beside.json") + " -o " + out, "is it the path of this");
  expectRefused(base + path_ + " --fov 5 -o " + out, "--fov");
  expectRefused(base + path_ + " --fov wide -o " + out, "fov");
  expectRefused(base + path_ + " --directions sideways -o " + out, "--directions");
  expectRefused(base + path_ + " --size 4 -o " + out, "--size");
  expectRefused(base + path_ + " --step-mm 0 -o " + out, "--step-mm");
  expectRefused(base + path_ + " --max-angle 100 -o " + out, "--max-angle");
  expectRefused(base + path_ + " --reading-speed 0 -o " + out, "--reading-speed");
  expectRefused(base + path_ + " -o " + file("bad.csv"), ".json");
  expectRefused(base + path_ + " --map " + file("map.stl") + " -o " + out, ".vtp");
  expectRefused(base + path_ + " --bogus 1 -o " + out, "bogus");
  expectRefused("coverage " + mask_ + " -o " + out, "--path");
  expectRefused(base + path_, "--out");
  // An output that is an input: the path, or the mask.
  const std::string before = readFile(path_);
  EXPECT_EQ(runCli(base + path_ + " -o " + path_).code, 2);
  EXPECT_EQ(readFile(path_), before);
  expectRefused("coverage " + file("absent.nrrd") + " --path " + path_ + " -o " + out,
                "absent.nrrd");
}
