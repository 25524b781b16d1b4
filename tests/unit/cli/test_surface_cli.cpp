// The contract of `viren-cli surface`: a mask to a mesh file in world LPS mm, the JSON line
// (output, triangles, area_mm2, volume_ml, seconds), the formats by extension, --label, and exit
// code 2 with a reason for bad input. Balls on an oblique, mirrored, anisotropic grid give the
// analytic area and volume; the colon phantom goes through phantom -> segment -> surface.
#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <vtkPolyData.h>

#include "CliRunner.h"
#include "RawNrrd.h"
#include "TestData.h"
#include "viren/io/Phantoms.h"
#include "viren/surface/Surface.h"

namespace {
using viren::test::runCli;
using P3 = std::array<double, 3>;

QJsonObject json(const std::string& text) {
  return QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
}

/// A grid rotated about a tilted axis and mirrored (det -1), anisotropic, origin off zero.
struct Grid : viren::test::TestGrid {
  Grid() {
    nx = 40, ny = 44, nz = 26;
    spacing = {0.8, 0.7, 1.3};
    origin = {-20.0, 12.0, -25.0};
    const double ax = 0.3, ay = -0.5, az = 0.8, th = std::sqrt(ax * ax + ay * ay + az * az);
    const double x = ax / th, y = ay / th, z = az / th, c = std::cos(th), s = std::sin(th),
                 t = 1 - c;
    const std::array<double, 9> r{t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
                                  t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
                                  t * x * z - s * y, t * y * z + s * x, t * z * z + c};
    dir = r;
    for (int row = 0; row < 3; ++row) dir[row * 3] = -r[row * 3];  // mirror axis i
  }
  P3 centre() const { return world((nx - 1) / 2.0, (ny - 1) / 2.0, (nz - 1) / 2.0); }
};

double dist(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// Writes a uint8 NRRD of the grid with the value `label(world)` per voxel.
void writeMask(const std::string& path, const Grid& g,
               const std::function<unsigned char(const P3&)>& label) {
  std::vector<unsigned char> v(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        v[i + g.nx * (j + static_cast<std::size_t>(g.ny) * k)] = label(g.world(i, j, k));
  viren::test::writeRawNrrdU8(path, g, v);
}

class SurfaceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = viren::test::scratchDir("cli_surface");
    centre_ = grid_.centre();
    ball_ = file("ball.nrrd");
    writeMask(ball_, grid_, [this](const P3& w) { return dist(w, centre_) <= 10.0 ? 1 : 0; });
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
  Grid grid_;
  P3 centre_;
  std::string ball_;
};

constexpr double kBallArea = 4 * M_PI * 100;                // mm2, r = 10 mm
constexpr double kBallMl = 4.0 / 3.0 * M_PI * 1000 / 1000;  // ml

}  // namespace

TEST_F(SurfaceCli, BallOnAnObliqueMirroredAnisotropicGridHasTheAnalyticAreaAndVolume) {
  const std::string stl = file("ball.stl");
  const viren::test::CliResult r = runCli("surface " + ball_ + " -o " + stl);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = json(r.out);
  for (const char* key : {"output", "triangles", "area_mm2", "volume_ml", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key << " missing in " << r.out;
  EXPECT_EQ(j["output"].toString().toStdString(), stl);
  const double area = j["area_mm2"].toDouble(), ml = j["volume_ml"].toDouble();
  std::printf(
      "ball r = 10 mm: area %.1f mm2 (analytic %.1f, %+.2f %%), volume %.4f ml "
      "(analytic %.4f, %+.2f %%), %d triangles, %.3f s\n",
      area, kBallArea, 100 * (area / kBallArea - 1), ml, kBallMl, 100 * (ml / kBallMl - 1),
      j["triangles"].toInt(), j["seconds"].toDouble());
  EXPECT_NEAR(area, kBallArea, 0.03 * kBallArea);
  EXPECT_NEAR(ml, kBallMl, 0.02 * kBallMl);
  EXPECT_GT(j["seconds"].toDouble(), 0);
  EXPECT_NE(r.err.find("wrote"), std::string::npos) << r.err;

  // The file holds the printed triangles, in world mm around the ball's centre.
  const vtkSmartPointer<vtkPolyData> mesh = viren::surface::readSurface(stl);
  EXPECT_EQ(mesh->GetNumberOfPolys(), j["triangles"].toInt());
  double lo = 1e9, hi = 0;
  P3 mean{0, 0, 0};
  for (vtkIdType p = 0; p < mesh->GetNumberOfPoints(); ++p) {
    double x[3];
    mesh->GetPoint(p, x);
    const double d = dist({x[0], x[1], x[2]}, centre_);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    for (int a = 0; a < 3; ++a) mean[a] += x[a] / mesh->GetNumberOfPoints();
  }
  EXPECT_GT(lo, 9.0);
  EXPECT_LT(hi, 11.0);
  EXPECT_LT(dist(mean, centre_), 0.2);

  // Every format by its extension; the re-read mesh has the printed triangles.
  for (const char* ext : {".obj", ".ply", ".vtp", ".STL"}) {
    const std::string out = file(std::string("ball") + ext);
    const viren::test::CliResult e =
        runCli("surface " + ball_ + " --smooth 10 --pass-band 0.05 -o " + out);
    ASSERT_EQ(e.code, 0) << ext << ": " << e.err;
    EXPECT_EQ(viren::surface::readSurface(out)->GetNumberOfPolys(),
              json(e.out)["triangles"].toInt())
        << ext;
    EXPECT_NEAR(json(e.out)["volume_ml"].toDouble(), kBallMl, 0.03 * kBallMl) << ext;
  }

  // Decimation halves the triangles and keeps the shape; a reduction makes a coarser mesh.
  const viren::test::CliResult d =
      runCli("surface " + ball_ + " --decimate 0.5 -o " + file("d.stl"));
  ASSERT_EQ(d.code, 0) << d.err;
  const double ratio = json(d.out)["triangles"].toDouble() / j["triangles"].toDouble();
  EXPECT_GT(ratio, 0.4);
  EXPECT_LT(ratio, 0.6);
  EXPECT_NEAR(json(d.out)["area_mm2"].toDouble(), kBallArea, 0.04 * kBallArea);
  EXPECT_NEAR(json(d.out)["volume_ml"].toDouble(), kBallMl, 0.03 * kBallMl);
  const viren::test::CliResult c =
      runCli("surface " + ball_ + " --reduction 2 -o " + file("c.ply"));
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_LT(json(c.out)["triangles"].toDouble(), 0.4 * j["triangles"].toDouble());
  EXPECT_NEAR(json(c.out)["volume_ml"].toDouble(), kBallMl, 0.06 * kBallMl);
}

TEST_F(SurfaceCli, LabelPicksTheOrganOfALabelMap) {
  // Label 1: the ball of radius 10 mm; label 2: a ball of radius 5 mm beside it.
  const P3 small = grid_.world(7, 8, 5);
  const std::string labels = file("labels.nrrd");
  writeMask(labels, grid_, [&](const P3& w) -> unsigned char {
    if (dist(w, small) <= 5.0) return 2;
    return dist(w, centre_) <= 10.0 ? 1 : 0;
  });
  ASSERT_GT(dist(small, centre_), 16);  // 1.9 mm apart
  const double smallMl = 4.0 / 3.0 * M_PI * 125 / 1000;
  auto run = [&](const std::string& opts) {
    const viren::test::CliResult r =
        runCli("surface " + labels + " " + opts + " -o " + file("l.stl"));
    EXPECT_EQ(r.code, 0) << opts << ": " << r.err;
    return json(r.out);
  };
  const QJsonObject one = run("--label 1"), two = run("--label 2"), all = run("");
  std::printf(
      "label 1 (r = 10 mm): %.4f ml (analytic %.4f); label 2 (r = 5 mm): %.4f ml "
      "(analytic %.4f)\n",
      one["volume_ml"].toDouble(), kBallMl, two["volume_ml"].toDouble(), smallMl);
  EXPECT_NEAR(one["volume_ml"].toDouble(), kBallMl, 0.02 * kBallMl);
  EXPECT_NEAR(two["volume_ml"].toDouble(), smallMl, 0.05 * smallMl);
  EXPECT_NEAR(all["volume_ml"].toDouble(),
              one["volume_ml"].toDouble() + two["volume_ml"].toDouble(), 0.01 * kBallMl);
  EXPECT_NEAR(all["triangles"].toDouble(),
              one["triangles"].toDouble() + two["triangles"].toDouble(), 2);
  const viren::test::CliResult absent =
      runCli("surface " + labels + " --label 3 -o " + file("x.stl"));
  EXPECT_EQ(absent.code, 2);
  EXPECT_NE(absent.err.find("label 3 is not in the mask"), std::string::npos) << absent.err;
}

TEST_F(SurfaceCli, ColonPhantomThroughPhantomSegmentSurface) {
  const std::string ct = file("colon.nrrd"), lumen = file("lumen.nrrd"), stl = file("colon.stl");
  ASSERT_EQ(runCli("phantom colon -o " + ct).code, 0);
  viren::PhantomOptions o;
  o.kind = "colon";
  const std::vector<viren::Vec3> curve = viren::colonCentreCurve(o);
  const viren::Vec3 seed = curve[curve.size() / 2];
  char seedText[96];
  std::snprintf(seedText, sizeof seedText, "%.3f,%.3f,%.3f", seed[0], seed[1], seed[2]);
  const viren::test::CliResult s =
      runCli("segment " + ct + " --seed " + seedText + " --lower -1100 --upper -500 -o " + lumen);
  ASSERT_EQ(s.code, 0) << s.err;
  const double segmentedMl = json(s.out)["volume_ml"].toDouble();

  const auto t0 = std::chrono::steady_clock::now();
  const viren::test::CliResult r = runCli("surface " + lumen + " -o " + stl);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = json(r.out);
  std::printf(
      "colon lumen surface (128 x 128 x 96): %d triangles, %.0f mm2, %.2f ml "
      "(segmented %.2f ml), %.3f s in the command, %.3f s wall\n",
      j["triangles"].toInt(), j["area_mm2"].toDouble(), j["volume_ml"].toDouble(), segmentedMl,
      j["seconds"].toDouble(), wall);
  // A closed lumen: the surface encloses what was segmented.
  EXPECT_NEAR(j["volume_ml"].toDouble(), segmentedMl, 0.02 * segmentedMl);
  EXPECT_GT(j["triangles"].toInt(), 20000);
  const vtkSmartPointer<vtkPolyData> mesh = viren::surface::readSurface(stl);
  EXPECT_EQ(mesh->GetNumberOfPolys(), j["triangles"].toInt());
  double b[6];
  mesh->GetBounds(b);
  EXPECT_GT(b[0], -63.5);
  EXPECT_LT(b[1], 63.5);
  EXPECT_GT(b[4], -71.25);
  EXPECT_LT(b[5], 71.25);
  // Decimated for a quick export: 80 % fewer triangles, the same volume within 2 %.
  const viren::test::CliResult d =
      runCli("surface " + lumen + " --reduction 2 --decimate 0.8 -o " + file("colon.obj"));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_LT(json(d.out)["triangles"].toInt(), j["triangles"].toInt() / 10);
  EXPECT_NEAR(json(d.out)["volume_ml"].toDouble(), segmentedMl, 0.03 * segmentedMl);
}

TEST_F(SurfaceCli, BadInputExitsTwoWithReason) {
  const std::string out = file("bad.stl");
  {
    std::ofstream f(file("corrupt.nrrd"), std::ios::binary);
    f << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 10 10 10\nencoding: raw\n\nshort";
  }
  writeMask(file("empty.nrrd"), grid_, [](const P3&) { return 0; });
  const std::pair<std::string, std::string> cases[] = {
      {"surface " + file("missing.nrrd") + " -o " + out, "missing.nrrd"},
      {"surface " + file("corrupt.nrrd") + " -o " + out, "truncated"},
      {"surface " + file("empty.nrrd") + " -o " + out, "no object voxels"},
      {"surface " + ball_ + " --label 2 -o " + out, "label 2 is not in the mask"},
      {"surface " + ball_ + " --label -1 -o " + out, "--label"},
      {"surface " + ball_ + " --decimate 1.5 -o " + out, "--decimate"},
      {"surface " + ball_ + " --decimate -0.1 -o " + out, "--decimate"},
      {"surface " + ball_ + " --reduction 0 -o " + out, "--reduction"},
      {"surface " + ball_ + " --reduction 17 -o " + out, "--reduction"},
      {"surface " + ball_ + " --reduction 1.5 -o " + out, "--reduction"},
      {"surface " + ball_ + " --smooth -1 -o " + out, "--smooth"},
      {"surface " + ball_ + " --pass-band 0 -o " + out, "--pass-band"},
      {"surface " + ball_ + " --pass-band abc -o " + out, "--pass-band"},
      {"surface " + ball_ + " -o " + file("bad.xyz"), "use .stl, .obj, .ply or .vtp"},
      {"surface " + ball_ + " -o " + file("bad"), "use .stl, .obj, .ply or .vtp"},
      {"surface " + ball_ + " -o " + file("nofolder/bad.stl"), "no such folder"},
      {"surface " + ball_, "--out"},
      {"surface -o " + out, "mask"},
      {"surface " + ball_ + " " + ball_ + " -o " + out, "mask"},
      {"surface " + ball_ + " --frobnicate 3 -o " + out, "frobnicate"},
  };
  for (const auto& [args, reason] : cases) {
    const viren::test::CliResult r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\nstdout: " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
  // The usage names every option.
  const viren::test::CliResult help = runCli("surface --help");
  EXPECT_EQ(help.code, 0);
  for (const char* opt : {"--label", "--reduction", "--smooth", "--pass-band", "--decimate", "-o"})
    EXPECT_NE(help.out.find(opt), std::string::npos) << opt;
}
