// The contract of `viren-cli hid-decode` and `viren-cli input-devices` (issue 17): the JSON lines
// of both report formats exactly, stdin, blank lines, report IDs the format does not use,
// malformed lines (exit 2 naming the line, the lines before printed), an unknown device, a
// missing file; the device list through the fake backend (VIREN_HID_REPLAY): an attached and a
// denied device, and [] without any.

#include <gtest/gtest.h>

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "CliRunner.h"
#include "TestData.h"

namespace {

using viren::test::runCli;

class InputCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = viren::test::scratchDir("cli_input"); }
  void TearDown() override { unsetenv("VIREN_HID_REPLAY"); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::filesystem::path dir_;
};

}  // namespace

TEST_F(InputCli, DecodesTheSplitFormat) {
  const std::string file = write("split.txt",
                                 "01 64 00 ce ff 00 00\n"
                                 "\n"
                                 "02 00 80 01 00 ff ff\n"
                                 "   \n"
                                 "03 03\n"
                                 "17 5a\n"  // a report ID the format does not use
                                 "03 00 02\n"
                                 "01 00 00 00 00 00 00\n");
  const auto r = runCli("hid-decode --device 046d:c626 '" + file + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "{\"buttons\":[],\"rotation\":[0,0,0],\"translation\":[100,-50,0]}\n"
            "{\"buttons\":[],\"rotation\":[-32768,1,-1],\"translation\":[100,-50,0]}\n"
            "{\"buttons\":[0,1],\"rotation\":[-32768,1,-1],\"translation\":[100,-50,0]}\n"
            "{\"buttons\":[0,1],\"rotation\":[-32768,1,-1],\"translation\":[100,-50,0]}\n"
            "{\"buttons\":[9],\"rotation\":[-32768,1,-1],\"translation\":[100,-50,0]}\n"
            "{\"buttons\":[9],\"rotation\":[-32768,1,-1],\"translation\":[0,0,0]}\n");
}

TEST_F(InputCli, DecodesTheCombinedFormatFromStdin) {
  const std::string file = write("combined.txt",
                                 "01 64 00 ce ff 00 00 5e 01 a2 fe 00 80\r\n"
                                 "02 01 00 01 00 01 00\r\n"  // not used by the combined format
                                 "3 1\r\n");
  const auto r = runCli("hid-decode --device 256f:c635 < '" + file + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "{\"buttons\":[],\"rotation\":[350,-350,-32768],\"translation\":[100,-50,0]}\n"
            "{\"buttons\":[],\"rotation\":[350,-350,-32768],\"translation\":[100,-50,0]}\n"
            "{\"buttons\":[0],\"rotation\":[350,-350,-32768],\"translation\":[100,-50,0]}\n");
  // The JSON fields as the contract names them.
  const QJsonObject o =
      QJsonDocument::fromJson(QByteArray::fromStdString(r.out.substr(0, r.out.find('\n'))))
          .object();
  EXPECT_EQ(o.value("translation").toArray().size(), 3);
  EXPECT_EQ(o.value("rotation").toArray()[2].toInt(), -32768);
  EXPECT_TRUE(o.value("buttons").isArray());
  // An empty input prints nothing.
  const auto empty = runCli("hid-decode --device 256f:c635 < /dev/null");
  EXPECT_EQ(empty.code, 0) << empty.err;
  EXPECT_EQ(empty.out, "");
}

TEST_F(InputCli, MalformedLinesExit2NamingTheLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"01 64 00 ce ff 00 00\n03 01\n01 zz 00\n", "line 3"},
      {"01 64 00 ce ff 00 00\n\n0x01 00\n", "line 3"},
      {"01 164 00\n", "line 1"},
      {"03 01\n01 64 00 ce\n", "line 2"},  // report 1 too short for the split format
      {"03\n", "line 1"},
      {"01,02\n", "line 1"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string file = write("bad" + std::to_string(i) + ".txt", cases[i].first);
    const auto r = runCli("hid-decode --device 046d:c626 '" + file + "'");
    EXPECT_EQ(r.code, 2) << cases[i].first;
    EXPECT_NE(r.err.find(cases[i].second), std::string::npos) << r.err;
    // The reports before the bad line were printed.
    std::size_t lines = 0;
    for (char c : r.out) lines += c == '\n';
    const int badLine = std::stoi(cases[i].second.substr(5));
    std::istringstream text(cases[i].first);
    std::string line;
    std::size_t before = 0;
    for (int n = 1; std::getline(text, line) && n < badLine; ++n) before += !line.empty();
    EXPECT_EQ(lines, before) << cases[i].first << r.out;
  }
  // A too-short report 1 for the combined format (a split device's line).
  const std::string file = write("short.txt", "01 64 00 ce ff 00 00\n");
  const auto r = runCli("hid-decode --device 256f:c635 '" + file + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("line 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("13"), std::string::npos) << r.err;
  // An endless line (/dev/zero) is refused by its length instead of filling the memory.
  const auto zero = runCli("hid-decode --device 046d:c626 /dev/zero");
  EXPECT_EQ(zero.code, 2);
  EXPECT_NE(zero.err.find("line 1: longer than 4096 characters"), std::string::npos) << zero.err;
}

TEST_F(InputCli, BadArgumentsExit2) {
  const std::string file = write("ok.txt", "03 01\n");
  for (const std::string& args :
       {"hid-decode --device 1234:5678 '" + file + "'", "hid-decode --device 046d '" + file + "'",
        "hid-decode --device xyz:c626 '" + file + "'", "hid-decode '" + file + "'",
        "hid-decode --device 046d:c626 '" + (dir_ / "missing.txt").string() + "'",
        "hid-decode --device 046d:c626 '" + file + "' '" + file + "'",
        "hid-decode --device 046d:c626 '" + dir_.string() + "'",
        std::string("input-devices extra")}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.out, "") << args;
  }
  const auto unknown = runCli("hid-decode --device 1234:5678 '" + file + "'");
  EXPECT_NE(unknown.err.find("not a 6-DOF device"), std::string::npos) << unknown.err;
  const auto missing =
      runCli("hid-decode --device 046d:c626 '" + (dir_ / "missing.txt").string() + "'");
  EXPECT_NE(missing.err.find("missing.txt"), std::string::npos) << missing.err;
}

TEST_F(InputCli, InputDevicesThroughTheReplayBackend) {
  const std::string script = write("devices.replay",
                                   "# an attached SpaceNavigator and a Compact without permission\n"
                                   "attach 046d:c626 /dev/hidraw4 SpaceNavigator\n"
                                   "deny 256f:c635 /dev/hidraw7\n"
                                   "attach 046d:c077 /dev/hidraw2 a mouse\n"
                                   "wait 50\n"
                                   "detach /dev/hidraw4\n");
  setenv("VIREN_HID_REPLAY", script.c_str(), 1);
  const auto r = runCli("input-devices");
  ASSERT_EQ(r.code, 0) << r.err;
  QJsonParseError err;
  const QJsonDocument doc = QJsonDocument::fromJson(QByteArray::fromStdString(r.out), &err);
  ASSERT_EQ(err.error, QJsonParseError::NoError) << r.out;
  ASSERT_TRUE(doc.isArray());
  const QJsonArray list = doc.array();
  ASSERT_EQ(list.size(), 2) << r.out;  // the mouse is not a 6-DOF device
  QJsonObject nav, compact;
  for (const auto& v : list)
    (v.toObject().value("product").toString() == "c626" ? nav : compact) = v.toObject();
  EXPECT_EQ(nav.value("vendor").toString(), "046d");
  EXPECT_EQ(nav.value("name").toString(), "SpaceNavigator");
  EXPECT_EQ(nav.value("format").toString(), "split");
  EXPECT_EQ(nav.value("buttons").toInt(), 2);
  EXPECT_EQ(nav.value("path").toString(), "/dev/hidraw4");
  EXPECT_EQ(nav.value("manufacturer").toString(), "3Dconnexion");
  EXPECT_EQ(nav.value("product_string").toString(), "SpaceNavigator");
  EXPECT_TRUE(nav.value("can_open").toBool());
  EXPECT_EQ(nav.value("why").toString(), "");
  EXPECT_EQ(compact.value("vendor").toString(), "256f");
  EXPECT_EQ(compact.value("format").toString(), "combined");
  EXPECT_FALSE(compact.value("can_open").toBool());
  EXPECT_TRUE(compact.value("can_open").isBool());
  EXPECT_NE(compact.value("why").toString().indexOf("no permission to read and write /dev/hidraw7"),
            -1);
  EXPECT_NE(compact.value("why").toString().indexOf("70-viren-6dof.rules"), -1);
}

TEST_F(InputCli, InputDevicesEmptyAndBrokenReplay) {
  setenv("VIREN_HID_REPLAY", write("empty.replay", "# nothing attached\n").c_str(), 1);
  auto r = runCli("input-devices");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "[]\n");
  setenv("VIREN_HID_REPLAY", (dir_ / "missing.replay").string().c_str(), 1);
  r = runCli("input-devices");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.replay"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  setenv("VIREN_HID_REPLAY", write("bad.replay", "attach 046d:c626 a\nwiat 10\n").c_str(), 1);
  r = runCli("input-devices");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
}
