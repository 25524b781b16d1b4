// The contract of `viren-cli markups`: a Slicer markups file written by hand (RAS) to the CSV
// table (header, one row per measurement with its value in mm / deg / mm2 and its LPS location),
// the JSON line {"output", "measurements"}, the re-export to .mrk.json that reads back to the same
// table, and exit code 2 with a reason for hostile input (truncated JSON, wrong types, NaN, no
// control points, a file over 64 MB), a bad extension, and an output that is the input.
#include <gtest/gtest.h>

#include <QJsonDocument>
#include <QJsonObject>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "CliRunner.h"
#include "TestData.h"

namespace {
using viren::test::runCli;

std::string slicerFile() {
  return std::string(VIREN_SOURCE_DIR) + "/tests/unit/measurement/data/slicer_markups_ras.mrk.json";
}

std::string readText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

class MarkupsCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = viren::test::scratchDir("cli_markups"); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }
  std::filesystem::path dir_;
};

}  // namespace

TEST_F(MarkupsCli, SlicerFileToCsv) {
  const std::string out = file("table.csv");
  const auto r = runCli("markups " + slicerFile() + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const QJsonObject j = QJsonDocument::fromJson(QByteArray::fromStdString(r.out)).object();
  EXPECT_EQ(j["output"].toString().toStdString(), out);
  EXPECT_EQ(j["measurements"].toInt(), 6);
  const auto l = lines(readText(out));
  ASSERT_EQ(l.size(), 7u) << readText(out);
  EXPECT_EQ(l[0], "name,kind,value,unit,x_mm,y_mm,z_mm");
  EXPECT_EQ(l[1], "F-1,point,,,-10.5,20,30");  // RAS (10.5, -20, 30) in LPS
  EXPECT_EQ(l[2], "F-2,point,,,-1,-2,3");
  EXPECT_EQ(l[3], "L,ruler,50,mm,0,0,0");
  EXPECT_EQ(l[4], "A,angle,60,deg,0,0,0");
  EXPECT_EQ(l[5], "OC,curve,30,mm,0,0,0");
  EXPECT_EQ(l[6], "CC,closed_contour,400,mm2,0,0,5");
}

TEST_F(MarkupsCli, ReExportReadsBackToTheSameTable) {
  const std::string lps = file("again.mrk.json");
  const auto r = runCli("markups " + slicerFile() + " -o " + lps);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(readText(lps).find("\"coordinateSystem\": \"LPS\""), std::string::npos);
  ASSERT_EQ(runCli("markups " + slicerFile() + " -o " + file("a.csv")).code, 0);
  ASSERT_EQ(runCli("markups " + lps + " -o " + file("b.csv")).code, 0);
  EXPECT_EQ(readText(file("a.csv")), readText(file("b.csv")));
}

TEST_F(MarkupsCli, BadInputExitsTwoWithAReason) {
  const std::string good = readText(slicerFile());
  ASSERT_FALSE(good.empty());
  struct Case {
    std::string name, text, words;
  };
  std::string nan = good, wrongType = good, empty = good;
  nan.replace(nan.find("[10.5, -20.0, 30.0]"), 19, "[NaN, -20.0, 30.0]");
  wrongType.replace(wrongType.find("[30.0, 40.0, 0.0]"), 17, "\"30, 40, 0\"");
  // The Line's two control points taken out: an empty list.
  const std::size_t line = empty.find("\"type\": \"Line\"");
  const std::size_t from = empty.find("\"controlPoints\": [", line) + 18;
  const std::size_t to = empty.find("\"measurements\"", from);
  empty.replace(from, to - from, "],\n");
  const std::vector<Case> cases{
      {"truncated.mrk.json", good.substr(0, good.size() / 3), "not valid JSON"},
      {"nan.mrk.json", nan, "not valid JSON"},
      {"type.mrk.json", wrongType, "\"position\" is not 3 numbers"},
      {"empty.mrk.json", empty, "no defined control points"},
  };
  for (const Case& c : cases) {
    const auto r = runCli("markups " + write(c.name, c.text) + " -o " + file("x.csv"));
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_NE(r.err.find(c.words), std::string::npos) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
  EXPECT_FALSE(std::filesystem::exists(file("x.csv")));

  const std::string huge = file("huge.mrk.json");
  { std::ofstream(huge) << "{"; }
  std::filesystem::resize_file(huge, (64ull << 20) + 1);
  const auto big = runCli("markups " + huge + " -o " + file("x.csv"));
  EXPECT_EQ(big.code, 2);
  EXPECT_NE(big.err.find("64 MB"), std::string::npos) << big.err;

  const auto ext = runCli("markups " + slicerFile() + " -o " + file("x.txt"));
  EXPECT_EQ(ext.code, 2);
  EXPECT_NE(ext.err.find(".csv or .mrk.json"), std::string::npos) << ext.err;
  EXPECT_EQ(runCli("markups " + slicerFile()).code, 2);  // no -o
  EXPECT_EQ(runCli("markups " + file("absent.mrk.json") + " -o " + file("x.csv")).code, 2);
}

TEST_F(MarkupsCli, NeverOverwritesTheInput) {
  const std::string in = write("mine.mrk.json", readText(slicerFile()));
  const std::string before = readText(in);
  const auto r = runCli("markups " + in + " -o " + in);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("input"), std::string::npos) << r.err;
  EXPECT_EQ(readText(in), before);
}
