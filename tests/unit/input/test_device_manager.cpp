// The fake HID backend (replay scripts, attach/deny/detach, reads with a timeout) and the
// DeviceManager on it: hot-plug within two scan periods, a device pulled out mid-stream, a
// denied device, the multi-axis interface, a read failure retried, stop() prompt.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "viren/core/Error.h"
#include "viren/input/DeviceManager.h"
#include "viren/input/Hid.h"
#include "viren/input/Profile.h"

using namespace viren;
using namespace viren::input;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

HidDeviceInfo device(const std::string& path, std::uint16_t vendor = 0x046d,
                     std::uint16_t product = 0xc626) {
  HidDeviceInfo d;
  d.path = path;
  d.vendor = vendor;
  d.product = product;
  d.usagePage = 1;
  d.usage = 8;
  return d;
}

/// Polls `done` every millisecond up to `limit`; true when it became true.
template <typename F>
bool waitFor(F done, std::chrono::milliseconds limit = 2000ms) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return done();
}

std::vector<std::uint8_t> split1(int x, int y, int z) {
  const auto lo = [](int v) { return static_cast<std::uint8_t>(v & 0xff); };
  const auto hi = [](int v) { return static_cast<std::uint8_t>((v >> 8) & 0xff); };
  return {1, lo(x), hi(x), lo(y), hi(y), lo(z), hi(z)};
}

}  // namespace

TEST(FakeHid, ParsesScripts) {
  const auto steps = FakeHidBackend::parseScript(
      "# a SpaceNavigator, then a denied Compact\n"
      "attach 046d:c626 fake0 My Navigator\n"
      "01 64 00 ce ff 00 00   # translation\n"
      "\n"
      "deny 256f:c635 fake1\n"
      "fake0: 03 01\n"
      "wait 20\n"
      "detach fake0\n"
      "loop\n");
  ASSERT_EQ(steps.size(), 7u);
  EXPECT_EQ(steps[0].kind, FakeHidBackend::Step::Kind::Attach);
  EXPECT_EQ(steps[0].device.path, "fake0");
  EXPECT_EQ(steps[0].device.productName, "My Navigator");
  EXPECT_EQ(steps[0].device.vendor, 0x046d);
  EXPECT_EQ(steps[1].kind, FakeHidBackend::Step::Kind::Report);
  EXPECT_EQ(steps[1].device.path, "fake0");
  EXPECT_EQ(steps[1].report.size(), 7u);
  EXPECT_EQ(steps[1].line, 3);
  EXPECT_EQ(steps[2].kind, FakeHidBackend::Step::Kind::Deny);
  EXPECT_EQ(steps[2].device.productName, "SpaceMouse Compact");  // the table's name
  EXPECT_EQ(steps[3].device.path, "fake0");
  EXPECT_EQ(steps[3].report, (std::vector<std::uint8_t>{3, 1}));
  EXPECT_EQ(steps[4].waitMs, 20);
  EXPECT_EQ(steps[5].kind, FakeHidBackend::Step::Kind::Detach);
  EXPECT_EQ(steps[6].kind, FakeHidBackend::Step::Kind::Loop);
}

TEST(FakeHid, MalformedScriptsNameTheLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"01 02\n", "line 1"},
      {"attach 046d:c626 a\nattahc 046d:c626 b\n", "line 2"},
      {"\n\nattach 046d fake0\n", "line 3"},
      {"attach 046d:c626\n", "line 1"},
      {"attach 046d:c626 a\nwait soon\n", "line 2"},
      {"attach 046d:c626 a\nwait -5\n", "line 2"},
      {"attach 046d:c626 a\nwait 10 20\n", "line 2"},
      {"attach 046d:c626 a\ndetach\n", "line 2"},
      {"attach 046d:c626 a\na: 01 2g\n", "line 2"},
      {"attach 046d:c626 a\na:\n", "line 2"},
      {"attach 046d:c626 a\nloop now\n", "line 2"},
  };
  for (const auto& [text, needle] : cases) {
    try {
      FakeHidBackend::parseScript(text);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

TEST(FakeHid, ReadsWaitForReportsAndFailWhenUnplugged) {
  FakeHidBackend b;
  b.attach(device("fake0"));
  b.attach(device("fake1", 0x256f, 0xc635), true);
  std::string why;
  EXPECT_EQ(b.open(device("fake1"), why), nullptr);
  EXPECT_NE(why.find("no permission"), std::string::npos) << why;
  EXPECT_NE(why.find("70-viren-6dof.rules"), std::string::npos) << why;
  EXPECT_EQ(b.open(device("nothing"), why), nullptr);
  EXPECT_NE(why.find("gone"), std::string::npos) << why;
  auto d = b.open(device("fake0"), why);
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(why.empty());
  std::uint8_t buffer[64];
  const auto t0 = Clock::now();
  EXPECT_EQ(d->read(buffer, sizeof buffer, 30), 0);  // nothing within the timeout
  EXPECT_GE(Clock::now() - t0, 25ms);
  b.push("fake0", split1(1, 2, 3));
  b.push("nothing", split1(1, 2, 3));  // not attached: ignored
  EXPECT_EQ(b.pending(), 1u);
  EXPECT_EQ(d->read(buffer, sizeof buffer, 30), 7);
  EXPECT_EQ(buffer[1], 1);
  // A report pushed while a reader waits wakes it.
  std::thread pusher([&] {
    std::this_thread::sleep_for(20ms);
    b.push("fake0", {3, 1});
  });
  EXPECT_EQ(d->read(buffer, sizeof buffer, 2000), 2);
  pusher.join();
  // A blocking read ends when the device goes.
  std::thread unplug([&] {
    std::this_thread::sleep_for(20ms);
    b.detach("fake0");
  });
  EXPECT_EQ(d->read(buffer, sizeof buffer, -1), -1);
  unplug.join();
  EXPECT_EQ(d->error(), "the device was unplugged");
  EXPECT_EQ(b.enumerate().size(), 1u);
}

TEST(FakeHid, QueueIsBounded) {
  FakeHidBackend b;
  b.attach(device("fake0"));
  for (std::size_t i = 0; i < FakeHidBackend::kMaxQueued + 10; ++i) b.push("fake0", {3, 0});
  EXPECT_EQ(b.pending(), FakeHidBackend::kMaxQueued);
}

TEST(FakeHid, ReplayRunsOnItsThreadAndStopsPromptly) {
  FakeHidBackend b;
  b.startReplay(FakeHidBackend::parseScript(
      "attach 046d:c626 fake0\n01 0a 00 00 00 00 00\nwait 10000\ndetach fake0\n"));
  ASSERT_TRUE(waitFor([&] { return b.pending() == 1; }));
  const auto t0 = Clock::now();
  b.stopReplay();  // ends the 10 s wait at once
  EXPECT_LT(Clock::now() - t0, 200ms);
  EXPECT_EQ(b.enumerate().size(), 1u);  // the detach never ran
}

TEST(DeviceManager, HotPlugWithinTwoScanPeriods) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b = *owned;
  const auto period = 100ms;  // the workstation's is 500 ms
  DeviceManager m(std::move(owned), period);
  m.start();
  EXPECT_TRUE(m.running());
  EXPECT_FALSE(m.active());
  std::this_thread::sleep_for(20ms);
  const auto plugged = Clock::now();
  b.attach(device("fake0"));
  ASSERT_TRUE(waitFor([&] { return m.active().has_value(); }));
  EXPECT_LE(Clock::now() - plugged, 2 * period);
  auto events = m.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, DeviceEvent::Kind::Attached);
  EXPECT_EQ(events[0].message, "SpaceNavigator (046d:c626) connected");
  // Reports drive its state.
  b.push("fake0", split1(100, -50, 7));
  b.push("fake0", {2, 0x10, 0, 0, 0, 0, 0});
  b.push("fake0", {1, 2});  // malformed: counted, not fatal
  b.push("fake0", {3, 2});
  ASSERT_TRUE(waitFor([&] { return m.active()->reports + m.active()->malformed == 4; }));
  const DeviceSnapshot s = *m.active();
  EXPECT_EQ(s.state.translation, (std::array<int, 3>{100, -50, 7}));
  EXPECT_EQ(s.state.rotation[0], 16);
  EXPECT_EQ(pressedButtons(s.state), (std::vector<int>{1}));
  EXPECT_EQ(s.malformed, 1u);
  EXPECT_EQ(s.reports, 3u);
  EXPECT_EQ(s.device.known.name, "SpaceNavigator");
  // Pulled out mid-stream: released with an event within two periods.
  b.push("fake0", split1(1, 1, 1));
  const auto pulled = Clock::now();
  b.detach("fake0");
  ASSERT_TRUE(waitFor([&] { return !m.active().has_value(); }));
  std::vector<DeviceEvent> gone;
  ASSERT_TRUE(waitFor([&] {
    for (DeviceEvent& e : m.takeEvents()) gone.push_back(std::move(e));
    return !gone.empty();
  }));
  EXPECT_LE(Clock::now() - pulled, 2 * period);
  EXPECT_EQ(gone.back().kind, DeviceEvent::Kind::Detached);
  EXPECT_EQ(gone.back().message, "SpaceNavigator (046d:c626) disconnected");
  EXPECT_TRUE(m.devices().empty());
  EXPECT_TRUE(m.snapshots().empty());
  const auto t0 = Clock::now();
  m.stop();
  EXPECT_LT(Clock::now() - t0, 200ms);
  EXPECT_FALSE(m.running());
}

TEST(DeviceManager, DetachEventsAndDeniedDevices) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b = *owned;
  DeviceManager m(std::move(owned), 1h);  // scans only when asked
  b.attach(device("fake0"));
  b.attach(device("fake1", 0x256f, 0xc635), true);
  b.attach(device("mouse", 0x046d, 0xc077));  // not a 6-DOF device: ignored
  m.scanNow();
  auto list = m.devices();
  ASSERT_EQ(list.size(), 2u);
  EXPECT_TRUE(list[0].open);
  EXPECT_FALSE(list[1].open);
  EXPECT_NE(list[1].whyNot.find("no permission to read and write fake1"), std::string::npos)
      << list[1].whyNot;
  auto events = m.takeEvents();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, DeviceEvent::Kind::OpenFailed);
  EXPECT_NE(events[1].message.find("SpaceMouse Compact (256f:c635) cannot be used"),
            std::string::npos);
  // A second scan does not repeat the refusal.
  m.scanNow();
  EXPECT_TRUE(m.takeEvents().empty());
  b.detach("fake0");
  b.detach("fake1");
  m.scanNow();
  events = m.takeEvents();
  ASSERT_EQ(events.size(), 2u);
  for (const DeviceEvent& e : events) EXPECT_EQ(e.kind, DeviceEvent::Kind::Detached);
  EXPECT_EQ(events[0].message, "SpaceNavigator (046d:c626) disconnected");
  EXPECT_TRUE(m.devices().empty());
  EXPECT_FALSE(m.active());
}

TEST(DeviceManager, PicksTheMultiAxisInterface) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b = *owned;
  DeviceManager m(std::move(owned), 1h);
  HidDeviceInfo keyboard = device("if0", 0x256f, 0xc652);
  keyboard.usagePage = 1;
  keyboard.usage = 6;  // the universal receiver's keyboard interface
  keyboard.interfaceNumber = 0;
  HidDeviceInfo axes = device("if1", 0x256f, 0xc652);
  axes.interfaceNumber = 1;
  b.attach(keyboard);
  b.attach(axes);
  m.scanNow();
  ASSERT_EQ(m.devices().size(), 1u);
  EXPECT_EQ(m.devices()[0].info.path, "if1");
  EXPECT_EQ(m.active()->device.info.path, "if1");
  // Without usages (a backend that does not report them) every interface is a candidate.
  auto owned2 = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b2 = *owned2;
  DeviceManager m2(std::move(owned2), 1h);
  keyboard.usagePage = keyboard.usage = axes.usagePage = axes.usage = 0;
  b2.attach(keyboard);
  b2.attach(axes);
  m2.scanNow();
  EXPECT_EQ(m2.devices().size(), 2u);
  EXPECT_EQ(m2.active()->device.info.path, "if0");  // opened first
}

TEST(DeviceManager, ReadFailureIsReleasedAndRetried) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b = *owned;
  DeviceManager m(std::move(owned), 1h);
  b.attach(device("fake0"));
  m.scanNow();
  ASSERT_TRUE(m.active());
  m.takeEvents();
  // The device is re-attached at the same path: the open handle's reads fail (the old device
  // is gone) while the path is still listed.
  b.attach(device("fake0"));
  ASSERT_TRUE(waitFor([&] { return !m.active().has_value(); }));
  m.scanNow();  // releases it: ReadFailed, not opened in the same scan
  auto events = m.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, DeviceEvent::Kind::ReadFailed);
  EXPECT_NE(events[0].message.find("the device was unplugged"), std::string::npos);
  EXPECT_FALSE(m.active());
  ASSERT_EQ(m.devices().size(), 1u);
  EXPECT_FALSE(m.devices()[0].open);
  m.scanNow();  // the next scan opens it again
  EXPECT_TRUE(m.active());
  events = m.takeEvents();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, DeviceEvent::Kind::Attached);
}

TEST(DeviceManager, VanishingWhileReadingAndStopIsPrompt) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b = *owned;
  DeviceManager m(std::move(owned), 20ms);
  std::atomic<int> observed{0};
  m.setReportObserver([&](const DeviceSnapshot&) { ++observed; });
  // The replay thread streams reports at 1 kHz, unplugs and re-plugs the device, looping.
  std::string script = "attach 046d:c626 fake0\n";
  for (int i = 0; i < 40; ++i)
    script += "01 0" + std::to_string(i % 10) + " 00 00 00 00 00\nwait 1\n";
  script += "detach fake0\nwait 30\n";
  b.startReplay(FakeHidBackend::parseScript(script + "loop\n"));
  m.start();
  ASSERT_TRUE(waitFor([&] { return observed.load() > 40; }, 5000ms));
  // Other threads read the state all the while.
  for (int i = 0; i < 200; ++i) {
    (void)m.active();
    (void)m.devices();
    (void)m.snapshots();
    std::this_thread::sleep_for(1ms);
  }
  bool sawDetach = false;
  for (const DeviceEvent& e : m.takeEvents())
    sawDetach = sawDetach || e.kind == DeviceEvent::Kind::Detached;
  EXPECT_TRUE(sawDetach);
  const auto t0 = Clock::now();
  m.stop();
  EXPECT_LT(Clock::now() - t0, 200ms);
  EXPECT_TRUE(m.snapshots().empty());
  m.stop();  // idempotent
  b.stopReplay();
}

TEST(DeviceManager, ProbeListsWhatCanBeOpened) {
  FakeHidBackend b;
  b.attach(device("fake0"));
  b.attach(device("fake1", 0x256f, 0xc635), true);
  b.attach(device("kbd", 0x1234, 0x5678));
  const auto list = probeDevices(b);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_TRUE(list[0].open);
  EXPECT_EQ(list[0].whyNot, "");
  EXPECT_FALSE(list[1].open);
  EXPECT_NE(list[1].whyNot.find("udev"), std::string::npos);
  EXPECT_TRUE(probeDevices(*std::make_unique<FakeHidBackend>()).empty());
}

TEST(DeviceManager, DestructorStopsEverything) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b = *owned;
  b.attach(device("fake0"));
  const auto t0 = Clock::now();
  {
    DeviceManager m(std::move(owned), 10ms);
    m.start();
    ASSERT_TRUE(waitFor([&] { return m.active().has_value(); }));
  }
  EXPECT_LT(Clock::now() - t0, 1000ms);
}

// A press and release that both come between two polls (a GUI thread busy rendering) still act
// once: the reader latches the press until takeActive() takes it.
TEST(DeviceManager, APressBetweenTwoPollsIsLatchedUntilTaken) {
  auto owned = std::make_unique<FakeHidBackend>();
  FakeHidBackend& b = *owned;
  DeviceManager m(std::move(owned), 100ms);
  m.start();
  b.attach(device("fake0"));
  ASSERT_TRUE(waitFor([&] { return m.active().has_value(); }));
  b.push("fake0", {3, 0x02});  // button 1 down
  b.push("fake0", {3, 0x00});  // and up again
  ASSERT_TRUE(waitFor([&] { return m.active()->reports == 2; }));
  EXPECT_EQ(m.active()->state.buttons, 0u);
  const auto taken = m.takeActive();
  ASSERT_TRUE(taken);
  EXPECT_EQ(taken->pressedSinceTaken, 0x02u);
  EXPECT_EQ(m.takeActive()->pressedSinceTaken, 0u) << "taken once";
  InputProfile profile = defaultProfile();
  profile.buttons = {{1, NavigationAction::Reverse}};
  InputDriver driver;
  const DriveStep step = driver.step(taken->state, profile, 0.008, taken->pressedSinceTaken);
  ASSERT_EQ(step.actions.size(), 1u);
  EXPECT_EQ(step.actions[0], NavigationAction::Reverse);
  EXPECT_TRUE(driver.step(taken->state, profile, 0.008).actions.empty());
}
