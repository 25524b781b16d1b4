// The input plugin's service without a display: a FakeHidBackend (a SpaceMouse Compact in the
// combined format, a SpaceNavigator in the split one) driving a NavigationPosition that stands
// for the camera's owner. A full forward push asks for the profile's top speed straight ahead at
// the service's own rate; a button acts once per press; plugging, refusing and unplugging are
// status messages; a device that vanishes mid-stream stops the motion; the profile comes from
// and goes to QSettings only when settings are used; a replay file that cannot be read is a
// message, not a crash.
#include <gtest/gtest.h>

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QSettings>
#include <QTemporaryDir>
#include <cmath>
#include <cstdlib>

#include "InputService.h"
#include "viren/core/NavigationPosition.h"
#include "viren/input/Hid.h"

using namespace viren;
using namespace std::chrono_literals;

namespace {

QCoreApplication& app() {
  static int argc = 1;
  static char name[] = "viren_input_plugin_tests";
  static char* argv[] = {name, nullptr};
  static QCoreApplication* a = QCoreApplication::instance() ? QCoreApplication::instance()
                                                            : new QCoreApplication(argc, argv);
  return *a;
}

template <typename F>
bool waitFor(F done, int ms = 5000) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms) {
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
    QCoreApplication::sendPostedEvents();
  }
  return done();
}

void pump(int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
}

input::HidDeviceInfo compact(const std::string& path = "fake0") {
  input::HidDeviceInfo d;
  d.path = path;
  d.vendor = 0x256f;
  d.product = 0xc635;
  d.productName = "SpaceMouse Compact";
  return d;
}

/// A combined-format report of the six axes.
std::vector<std::uint8_t> axes(int tx, int ty, int tz, int rx, int ry, int rz) {
  std::vector<std::uint8_t> r{1};
  for (int v : {tx, ty, tz, rx, ry, rz}) {
    const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
    r.push_back(static_cast<std::uint8_t>(u & 0xff));
    r.push_back(static_cast<std::uint8_t>(u >> 8));
  }
  return r;
}

struct Recorder {
  std::vector<NavigationMotion> motions;
  std::vector<NavigationAction> actions;
  QStringList messages;
  void attach(NavigationPosition& nav, InputService& s) {
    QObject::connect(&nav, &NavigationPosition::motionRequested,
                     [this](const NavigationMotion& m) { motions.push_back(m); });
    QObject::connect(&nav, &NavigationPosition::actionRequested,
                     [this](int a) { actions.push_back(static_cast<NavigationAction>(a)); });
    QObject::connect(&s, &InputService::statusMessage, [this](const QString& m) { messages << m; });
  }
  bool said(const QString& part) const {
    for (const QString& m : messages)
      if (m.contains(part)) return true;
    return false;
  }
};

class InputServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    app();
    auto b = std::make_unique<input::FakeHidBackend>();
    fake = b.get();
    backend = std::move(b);
  }
  std::unique_ptr<InputService> start() {
    auto s = std::make_unique<InputService>(nav, std::move(backend), 50ms);
    rec.attach(nav, *s);
    return s;
  }
  NavigationPosition nav;
  std::unique_ptr<input::HidBackend> backend;
  input::FakeHidBackend* fake = nullptr;
  Recorder rec;
};

}  // namespace

TEST_F(InputServiceTest, AFullForwardPushAsksForTheTopSpeedStraightAheadAtTheServicesRate) {
  fake->attach(compact());
  auto s = start();
  ASSERT_TRUE(waitFor([&] { return s->deviceActive(); }));
  EXPECT_TRUE(rec.said("SpaceMouse Compact")) << rec.messages.join("; ").toStdString();
  EXPECT_TRUE(rec.motions.empty());  // at rest nothing is asked
  // The default profile: device y towards the user, so pushing away (negative y) is forward;
  // full deflection (the full scale) at sensitivity 1 is the top speed.
  const input::InputProfile& p = s->profile();
  fake->push("fake0", axes(0, -static_cast<int>(p.fullScale), 0, 0, 0, 0));
  ASSERT_TRUE(waitFor([&] { return !rec.motions.empty(); }));
  rec.motions.clear();
  QElapsedTimer t;
  t.start();
  pump(400);
  const double wall = t.elapsed() / 1000.0;
  ASSERT_GT(rec.motions.size(), 15u);  // 125 Hz: about 50 in 0.4 s
  double seconds = 0;
  for (const NavigationMotion& m : rec.motions) {
    EXPECT_NEAR(m.translationMmPerS[2], p.maxSpeedMmPerS, 1e-9);
    EXPECT_NEAR(m.translationMmPerS[0], 0, 1e-12);
    EXPECT_NEAR(m.translationMmPerS[1], 0, 1e-12);
    for (double r : m.rotationRadPerS) EXPECT_NEAR(r, 0, 1e-12);
    EXPECT_GT(m.seconds, 0);
    EXPECT_LE(m.seconds, 0.5);
    seconds += m.seconds;
  }
  // The seconds add up to the time that passed: the camera moves at the device's speed.
  EXPECT_NEAR(seconds, wall, 0.05);
  // A twist about the device's z axis turns the view (yaw), nothing else.
  rec.motions.clear();
  fake->push("fake0", axes(0, 0, 0, 0, 0, static_cast<int>(p.fullScale)));
  ASSERT_TRUE(waitFor(
      [&] { return !rec.motions.empty() && rec.motions.back().translationMmPerS[2] == 0; }));
  const NavigationMotion& m = rec.motions.back();
  EXPECT_NEAR(std::abs(m.rotationRadPerS[0]), p.maxTurnDegPerS * M_PI / 180, 1e-9);
  EXPECT_EQ(m.rotationRadPerS[1], 0);
  EXPECT_EQ(m.rotationRadPerS[2], 0);
  // Released: the motion stops.
  fake->push("fake0", axes(0, 0, 0, 0, 0, 0));
  ASSERT_TRUE(waitFor([&] { return !s->lastAxes().moving(); }));
  const size_t n = rec.motions.size();
  pump(100);
  EXPECT_EQ(rec.motions.size(), n);
}

TEST_F(InputServiceTest, AButtonActsOncePerPress) {
  fake->attach(compact());
  auto s = start();
  ASSERT_TRUE(waitFor([&] { return s->deviceActive(); }));
  // Button 0 is the autopilot, button 1 reverse (the default profile).
  fake->push("fake0", {3, 0x01});
  ASSERT_TRUE(waitFor([&] { return !rec.actions.empty(); }));
  pump(100);  // held: no second action
  ASSERT_EQ(rec.actions.size(), 1u);
  EXPECT_EQ(rec.actions[0], NavigationAction::ToggleAutopilot);
  // The drive samples the state every tick: a release seen before the next press (a press
  // lasts far longer than a tick).
  fake->push("fake0", {3, 0x00});
  ASSERT_TRUE(waitFor([&] { return s->lastState().buttons == 0; }));
  fake->push("fake0", {3, 0x02});
  ASSERT_TRUE(waitFor([&] { return rec.actions.size() == 2; }));
  EXPECT_EQ(rec.actions[1], NavigationAction::Reverse);
  // Another mapping applies at once.
  input::InputProfile p = s->profile();
  p.buttons = {{1, NavigationAction::MarkFinding}};
  s->setProfile(p);
  fake->push("fake0", {3, 0x00});
  ASSERT_TRUE(waitFor([&] { return s->lastState().buttons == 0; }));
  fake->push("fake0", {3, 0x02});
  ASSERT_TRUE(waitFor([&] { return rec.actions.size() == 3; }));
  pump(50);
  ASSERT_EQ(rec.actions.size(), 3u);
  EXPECT_EQ(rec.actions[2], NavigationAction::MarkFinding);
}

TEST_F(InputServiceTest, HotPlugIsSaidAndAVanishingDeviceStopsTheCamera) {
  auto s = start();
  pump(120);
  EXPECT_FALSE(s->deviceActive());
  EXPECT_TRUE(s->deviceList().empty());
  int devicesChanged = 0;
  QObject::connect(s.get(), &InputService::devicesChanged, [&] { ++devicesChanged; });
  // Plugged in while running: said within two scan periods.
  input::HidDeviceInfo nav3 = compact("fake1");
  nav3.vendor = 0x046d;
  nav3.product = 0xc626;
  nav3.productName = "SpaceNavigator";
  QElapsedTimer t;
  t.start();
  fake->attach(nav3);
  ASSERT_TRUE(waitFor([&] { return s->deviceActive(); }, 2000));
  EXPECT_LT(t.elapsed(), 2000);
  EXPECT_TRUE(rec.said("046d:c626")) << rec.messages.join("; ").toStdString();
  EXPECT_GT(devicesChanged, 0);
  ASSERT_EQ(s->deviceList().size(), 1u);
  EXPECT_TRUE(s->deviceList()[0].open);
  // The split format: report 1 is the translation.
  fake->push("fake1", {1, 0x00, 0x00, 0xa2, 0xfe, 0x00, 0x00});  // y = -350
  ASSERT_TRUE(waitFor([&] { return rec.motions.size() > 5; }));
  EXPECT_GT(rec.motions.back().translationMmPerS[2], 0);
  // Unplugged mid-stream: a message, the device released, no more motion.
  const int messages = rec.messages.size();
  fake->detach("fake1");
  ASSERT_TRUE(waitFor([&] { return !s->deviceActive(); }, 2000));
  EXPECT_GT(rec.messages.size(), messages);
  EXPECT_FALSE(s->lastAxes().moving());
  const size_t n = rec.motions.size();
  pump(150);
  EXPECT_EQ(rec.motions.size(), n);
  // A device that cannot be opened is listed with the reason.
  input::HidDeviceInfo denied = compact("fake2");
  fake->attach(denied, true);
  ASSERT_TRUE(waitFor([&] { return !s->deviceList().empty(); }, 2000));
  EXPECT_FALSE(s->deviceList()[0].open);
  EXPECT_FALSE(s->deviceList()[0].whyNot.empty());
  EXPECT_FALSE(s->deviceActive());
}

TEST_F(InputServiceTest, TheProfileComesFromAndGoesToTheSettingsOnlyWhenTheyAreUsed) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  QSettings::setDefaultFormat(QSettings::IniFormat);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, dir.path());
  QCoreApplication::setOrganizationName("VirEnInputTest");
  QSettings().clear();
  input::InputProfile stored = input::defaultProfile();
  stored.name = "Mine";
  stored.maxSpeedMmPerS = 50;
  stored.keys = {{"endoscopic.forward", {"I"}}};
  QSettings().setValue("input/profile", QString::fromStdString(input::profileToJson(stored)));
  input::InputProfile other = input::defaultProfile();
  other.dominantAxis = true;
  QSettings().setValue("input/profiles/Other", QString::fromStdString(input::profileToJson(other)));

  auto s = start();
  EXPECT_EQ(s->profile(), input::defaultProfile());  // not read before settings are allowed
  int changes = 0;
  QObject::connect(s.get(), &InputService::profileChanged, [&] { ++changes; });
  s->setUseSettings(true);
  EXPECT_EQ(s->profile(), stored);
  EXPECT_EQ(changes, 1);
  ASSERT_EQ(s->savedProfileNames(), QStringList{"Other"});
  other.name = "Default";
  EXPECT_EQ(s->savedProfile("Other")->dominantAxis, true);

  // Changes are written back, keys included.
  s->setProfileKeys({{"endoscopic.forward", {"K"}}});
  input::InputProfile back =
      input::profileFromJson(QSettings().value("input/profile").toString().toStdString());
  EXPECT_EQ(back.keys.at("endoscopic.forward"), std::vector<std::string>{"K"});
  EXPECT_EQ(back.maxSpeedMmPerS, 50);
  s->saveProfile("Fast", s->profile());
  EXPECT_TRUE(QSettings().contains("input/profiles/Fast"));
  EXPECT_EQ(s->savedProfile("Fast")->name, "Fast");
  s->deleteSavedProfile("Other");
  EXPECT_FALSE(QSettings().contains("input/profiles/Other"));

  // A malformed stored profile: said, the default used.
  QSettings().setValue("input/profile",
                       "{\"format\": \"viren-input-profile\", \"full_scale\": -4}");
  s->setUseSettings(true);
  EXPECT_EQ(s->profile(), input::defaultProfile());
  EXPECT_TRUE(rec.said("could not be read")) << rec.messages.join("; ").toStdString();

  // Without settings: the default, nothing written.
  QSettings().setValue("input/profile", QString::fromStdString(input::profileToJson(stored)));
  s->setUseSettings(false);
  EXPECT_EQ(s->profile(), input::defaultProfile());
  input::InputProfile p = s->profile();
  p.maxSpeedMmPerS = 7;
  s->setProfile(p);
  s->saveProfile("Unsaved", p);
  EXPECT_EQ(input::profileFromJson(QSettings().value("input/profile").toString().toStdString()),
            stored);
  EXPECT_FALSE(QSettings().contains("input/profiles/Unsaved"));
  QSettings().clear();
}

TEST_F(InputServiceTest, AReplayFileThatCannotBeReadIsAMessageAndNoDevices) {
  setenv("VIREN_HID_REPLAY", "/nonexistent/replay.txt", 1);
  InputService s(nav);
  unsetenv("VIREN_HID_REPLAY");
  QStringList messages;
  QObject::connect(&s, &InputService::statusMessage, [&](const QString& m) { messages << m; });
  EXPECT_EQ(s.devices(), nullptr);
  EXPECT_FALSE(s.backendError().isEmpty());
  ASSERT_TRUE(waitFor([&] { return !messages.isEmpty(); }, 1000));
  EXPECT_EQ(messages[0], s.backendError());
  s.tick(0.01);  // nothing to drive, no crash
  EXPECT_TRUE(s.deviceList().empty());
}

TEST_F(InputServiceTest, ALongStallMovesAtMostHalfASecondsWorth) {
  fake->attach(compact());
  auto s = start();
  ASSERT_TRUE(waitFor([&] { return s->deviceActive(); }));
  fake->push("fake0", axes(0, -350, 0, 0, 0, 0));
  ASSERT_TRUE(waitFor([&] { return !rec.motions.empty(); }));
  std::this_thread::sleep_for(700ms);  // the GUI thread blocked (a modal dialog, a debugger)
  rec.motions.clear();
  pump(30);
  ASSERT_FALSE(rec.motions.empty());
  EXPECT_LE(rec.motions.front().seconds, 0.5);
  EXPECT_GE(rec.motions.front().seconds, 0.45);
}
