// PathItem and readPathJson: a PATH.json of viren-cli centerline read back (points, radii,
// skeleton branches), and clear errors for files that are not paths.
#include <gtest/gtest.h>

#include <fstream>

#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"

using namespace viren;

namespace {
std::string write(const std::string& name, const std::string& text) {
  const auto p = test::scratchDir("path_item") / name;
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(PathItem, ReadsPointsRadiiAndSkeleton) {
  const std::string f = write("ok.json", R"({"points_mm": [[0, 0, 0], [3, 4, 0], [3, 4, 12]],
    "radius_mm": [2, 2.5, 3], "length_mm": 17,
    "skeleton": {"branches": [{"points_mm": [[0, 0, 0], [1, 1, 1]]}, {"points_mm": [[5, 5, 5]]}]}})");
  const PathData d = readPathJson(f);
  ASSERT_EQ(d.pointsMm.size(), 3u);
  EXPECT_EQ(d.pointsMm[1], (Vec3{3, 4, 0}));
  EXPECT_EQ(d.radiusMm, (std::vector<double>{2, 2.5, 3}));
  EXPECT_DOUBLE_EQ(d.lengthMm(), 17.0);
  ASSERT_EQ(d.skeletonMm.size(), 1u);  // the one-point branch is not a polyline
  EXPECT_EQ(d.lumenId, 0u);            // read from a file: no lumen item yet
  EXPECT_TRUE(d.fillCavities);         // no "preparation": the defaults
  EXPECT_EQ(d.closeMm, 0.0);
  const PathData p = readPathJson(write("prep.json", R"({"points_mm": [[0, 0, 0], [1, 0, 0]],
    "preparation": {"fill_cavities": false, "close_mm": 1.5}})"));
  EXPECT_FALSE(p.fillCavities);
  EXPECT_DOUBLE_EQ(p.closeMm, 1.5);

  Study s;
  auto item = std::make_shared<PathItem>(d);
  const ItemId id = s.addItem(item);
  EXPECT_EQ(s.itemAs<PathItem>(id)->typeName(), "path");
  EXPECT_EQ(s.itemsOf<PathItem>().size(), 1u);
}

TEST(PathItem, BadFilesGiveClearErrors) {
  auto message = [](const std::string& f) {
    try {
      readPathJson(f);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("/nonexistent/p.json").find("cannot open"), std::string::npos);
  EXPECT_NE(message(write("trunc.json", R"({"points_mm": [[0, 0, 0], [1)")).find("not JSON"),
            std::string::npos);
  EXPECT_NE(message(write("nopts.json", R"({"length_mm": 3})")).find("no points_mm"),
            std::string::npos);
  EXPECT_NE(message(write("one.json", R"({"points_mm": [[0, 0, 0]]})")).find("at least two"),
            std::string::npos);
  EXPECT_NE(message(write("pair.json", R"({"points_mm": [[0, 0], [1, 1]]})")).find("triples"),
            std::string::npos);
  EXPECT_NE(
      message(write("close.json",
                    R"({"points_mm": [[0, 0, 0], [1, 1, 1]], "preparation": {"close_mm": -2}})"))
          .find("close_mm"),
      std::string::npos);
  EXPECT_NE(
      message(write("text.json", R"({"points_mm": [["a", 0, 0], [1, 1, 1]]})")).find("triples"),
      std::string::npos);
}
