// The known-device table, the report decoder of both formats, the hex report lines and the udev
// rule that must list every device of the table (packaging/udev/70-viren-6dof.rules).

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "viren/core/Error.h"
#include "viren/input/Devices.h"

using namespace viren;
using namespace viren::input;

namespace {

DeviceState apply(ReportFormat f, const std::vector<std::uint8_t>& r, DeviceState s = {}) {
  applyReport(f, r.data(), r.size(), s);
  return s;
}

}  // namespace

TEST(InputDevices, TableRowsAreUniqueAndComplete) {
  std::set<std::pair<int, int>> seen;
  for (const KnownDevice& d : knownDevices()) {
    EXPECT_TRUE(seen.insert({d.vendor, d.product}).second) << vidPidText(d.vendor, d.product);
    EXPECT_FALSE(d.name.empty());
    EXPECT_GT(d.buttons, 0) << d.name;
    EXPECT_LE(d.buttons, 64) << d.name;
    EXPECT_TRUE(d.vendor == 0x046d || d.vendor == 0x256f) << d.name;
  }
  // The devices the issue names, with their formats.
  const std::vector<std::tuple<int, int, ReportFormat>> named = {
      {0x046d, 0xc626, ReportFormat::Split},    {0x046d, 0xc627, ReportFormat::Split},
      {0x046d, 0xc629, ReportFormat::Split},    {0x256f, 0xc635, ReportFormat::Combined},
      {0x256f, 0xc62e, ReportFormat::Combined}, {0x256f, 0xc62f, ReportFormat::Combined},
      {0x256f, 0xc652, ReportFormat::Combined}, {0x046d, 0xc62b, ReportFormat::Combined},
      {0x256f, 0xc633, ReportFormat::Combined}};
  for (const auto& [v, p, f] : named) {
    const KnownDevice* d =
        findKnownDevice(static_cast<std::uint16_t>(v), static_cast<std::uint16_t>(p));
    ASSERT_NE(d, nullptr) << std::hex << v << ":" << p;
    EXPECT_EQ(d->format, f) << d->name;
  }
  EXPECT_EQ(findKnownDevice(0x046d, 0xc077), nullptr);  // a Logitech mouse
  EXPECT_EQ(findKnownDevice(0x046d, 0xc626)->name, "SpaceNavigator");
}

TEST(InputDevices, VidPidText) {
  EXPECT_EQ(vidPidText(0x46d, 0xc626), "046d:c626");
  std::uint16_t v = 0, p = 0;
  parseVidPid("256F:C635", v, p);
  EXPECT_EQ(v, 0x256f);
  EXPECT_EQ(p, 0xc635);
  parseVidPid("0x46d:0xc626", v, p);
  EXPECT_EQ(v, 0x046d);
  EXPECT_EQ(p, 0xc626);
  for (const char* bad : {"", "046d", "046d:", ":c626", "046dc626", "12345:1", "04 6d:c626",
                          "g46d:c626", "046d:c626:1", "-1:c626"})
    EXPECT_THROW(parseVidPid(bad, v, p), Error) << bad;
}

TEST(InputDevices, SplitFormatReports) {
  const ReportFormat f = ReportFormat::Split;
  // Report 1: translation 100, -50, 32767; report 2: rotation -32768, 1, -1.
  DeviceState s = apply(f, {0x01, 0x64, 0x00, 0xce, 0xff, 0xff, 0x7f});
  EXPECT_EQ(s.translation, (std::array<int, 3>{100, -50, 32767}));
  EXPECT_EQ(s.rotation, (std::array<int, 3>{0, 0, 0}));
  s = apply(f, {0x02, 0x00, 0x80, 0x01, 0x00, 0xff, 0xff}, s);
  EXPECT_EQ(s.translation, (std::array<int, 3>{100, -50, 32767}));  // kept
  EXPECT_EQ(s.rotation, (std::array<int, 3>{-32768, 1, -1}));
  // Report 3: buttons 0 and 1 (SpaceNavigator), then 9 of a second byte.
  s = apply(f, {0x03, 0x03}, s);
  EXPECT_EQ(pressedButtons(s), (std::vector<int>{0, 1}));
  s = apply(f, {0x03, 0x00, 0x02}, s);
  EXPECT_EQ(pressedButtons(s), (std::vector<int>{9}));
  s = apply(f, {0x03, 0x00}, s);
  EXPECT_TRUE(pressedButtons(s).empty());
  EXPECT_EQ(s.translation[0], 100);
  // A longer report (a device padding to 8 bytes) reads the first six bytes after the ID.
  s = apply(f, {0x01, 0x01, 0x00, 0x02, 0x00, 0x03, 0x00, 0xaa}, s);
  EXPECT_EQ(s.translation, (std::array<int, 3>{1, 2, 3}));
}

TEST(InputDevices, CombinedFormatReports) {
  const ReportFormat f = ReportFormat::Combined;
  const DeviceState s =
      apply(f, {0x01, 0x64, 0x00, 0xce, 0xff, 0x00, 0x00, 0x5e, 0x01, 0xa2, 0xfe, 0x00, 0x80});
  EXPECT_EQ(s.translation, (std::array<int, 3>{100, -50, 0}));
  EXPECT_EQ(s.rotation, (std::array<int, 3>{350, -350, -32768}));
  // Report 2 is not used by the combined format: the state stays.
  DeviceState t = s;
  const std::vector<std::uint8_t> r2 = {0x02, 0x01, 0x00, 0x01, 0x00, 0x01, 0x00};
  EXPECT_FALSE(applyReport(f, r2.data(), r2.size(), t));
  EXPECT_EQ(t, s);
  // Buttons of the SpaceMouse Enterprise's 31: bit 30 of the fourth byte.
  t = apply(f, {0x03, 0x00, 0x00, 0x00, 0x40}, t);
  EXPECT_EQ(pressedButtons(t), (std::vector<int>{30}));
}

TEST(InputDevices, UnknownAndShortReports) {
  DeviceState s;
  s.translation = {1, 2, 3};
  const DeviceState before = s;
  // A wireless receiver's battery report (0x17) and a vendor report leave the state.
  for (std::vector<std::uint8_t> r : {std::vector<std::uint8_t>{0x17, 0x5a},
                                      std::vector<std::uint8_t>{0xff, 1, 2, 3, 4, 5, 6, 7}}) {
    EXPECT_FALSE(applyReport(ReportFormat::Split, r.data(), r.size(), s));
    EXPECT_FALSE(applyReport(ReportFormat::Combined, r.data(), r.size(), s));
  }
  EXPECT_EQ(s, before);
  // Short known reports throw and keep the state; the message says the lengths.
  const std::vector<std::uint8_t> shortSplit = {0x01, 0x64, 0x00, 0xce};
  try {
    applyReport(ReportFormat::Split, shortSplit.data(), shortSplit.size(), s);
    ADD_FAILURE() << "a short report was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("4 bytes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7"), std::string::npos) << e.what();
  }
  // A split-length report 1 is short for the combined format.
  const std::vector<std::uint8_t> seven = {0x01, 1, 0, 2, 0, 3, 0};
  EXPECT_THROW(applyReport(ReportFormat::Combined, seven.data(), seven.size(), s), Error);
  const std::vector<std::uint8_t> noButtons = {0x03};
  EXPECT_THROW(applyReport(ReportFormat::Split, noButtons.data(), noButtons.size(), s), Error);
  EXPECT_THROW(applyReport(ReportFormat::Split, nullptr, 0, s), Error);
  EXPECT_EQ(s, before);
}

TEST(InputDevices, HexReportLines) {
  EXPECT_EQ(parseHexReport("01 64 00 ce ff"),
            (std::vector<std::uint8_t>{0x01, 0x64, 0x00, 0xce, 0xff}));
  EXPECT_EQ(parseHexReport("  1\tA  fF \r"), (std::vector<std::uint8_t>{0x01, 0x0a, 0xff}));
  for (const char* bad : {"", "   ", "01 164", "0x01", "zz", "01,02", "01 0g", "-1"})
    EXPECT_THROW(parseHexReport(bad), Error) << "'" << bad << "'";
}

// Every device of the table has its line in the udev rule, so the table and the rule cannot
// drift apart.
TEST(InputDevices, UdevRuleListsEveryKnownDevice) {
  const std::string file = std::string(VIREN_SOURCE_DIR) + "/packaging/udev/70-viren-6dof.rules";
  std::ifstream in(file);
  ASSERT_TRUE(in) << "cannot read " << file;
  std::set<std::string> ruled;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    EXPECT_NE(line.find("KERNEL==\"hidraw*\""), std::string::npos) << line;
    EXPECT_NE(line.find("TAG+=\"uaccess\""), std::string::npos) << line;
    EXPECT_NE(line.find("MODE=\"0660\""), std::string::npos) << line;
    const auto v = line.find("ATTRS{idVendor}==\""), p = line.find("ATTRS{idProduct}==\"");
    ASSERT_NE(v, std::string::npos) << line;
    ASSERT_NE(p, std::string::npos) << line;
    ruled.insert(line.substr(v + 18, 4) + ":" + line.substr(p + 19, 4));
  }
  for (const KnownDevice& d : knownDevices())
    EXPECT_TRUE(ruled.count(vidPidText(d.vendor, d.product)))
        << d.name << " (" << vidPidText(d.vendor, d.product) << ") has no line in " << file;
  EXPECT_EQ(ruled.size(), knownDevices().size()) << "the rule lists devices the table lacks";
}
