// The input devices through the workstation (issue 17), with VIREN_HID_REPLAY naming a replay
// script written here (FakeHidBackend): a SpaceMouse Compact (combined format) attached at once
// is said in the status bar within two seconds; pushed forward, it flies the endoscopic camera
// along a tube's path at the profile's speed; unplugged mid-flight (the script loops: attached,
// pushing, gone), it is said and the camera stops. Edit > Input Settings...: the axis bars follow
// the replay and a sensitivity changed applies at once; a key given to two commands is shown in
// red with both named and OK / Apply wait; export, reset and import bring the settings back, a
// bad file is a message and changes nothing; Cancel restores; the dialog fits 1366 x 768 and its
// Devices page matches a screenshot baseline.
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFileDialog>
#include <QInputDialog>
#include <QKeySequenceEdit>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMessageBox>
#include <QOpenGLWidget>
#include <QPushButton>
#include <QStatusBar>
#include <QTabWidget>
#include <QTableWidget>
#include <QTest>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "GuiTestSupport.h"
#include "ImageCompare.h"
#include "MainWindow.h"
#include "StenosisTube.h"
#include "TestData.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/VolumeIO.h"
#include "viren/input/Profile.h"
#include "viren/ui/KeyBindings.h"
#include "viren/ui/LayoutManager.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

using namespace viren;

namespace {

template <typename F>
bool waitFor(F done, int ms = 20000) {
  QElapsedTimer t;
  t.start();
  while (!done() && t.elapsed() < ms) QTest::qWait(10);
  return done();
}

/// Writes a replay script into `dir`; returns its path.
std::string writeScript(const std::filesystem::path& dir, const std::string& name,
                        const std::string& text) {
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

/// The status bar's messages with the milliseconds since `clock` started.
struct StatusLog {
  std::vector<std::pair<qint64, QString>> messages;
  void attach(MainWindow& w, const QElapsedTimer& clock) {
    QObject::connect(w.statusBar(), &QStatusBar::messageChanged, &w,
                     [this, &clock](const QString& m) {
                       if (!m.isEmpty()) messages.emplace_back(clock.elapsed(), m);
                     });
  }
  /// The index of the first message from `from` on that contains `part`, -1 when none.
  int find(const QString& part, size_t from = 0) const {
    for (size_t i = from; i < messages.size(); ++i)
      if (messages[i].second.contains(part)) return static_cast<int>(i);
    return -1;
  }
};

/// Runs `answer` on the next modal dialog other than `under` once it shows (a file dialog, a
/// message box opened from the settings), rejecting it if `answer` leaves it open; up to 5 s.
void whenModal(QWidget* under, std::function<void(QDialog*)> answer) {
  auto* timer = new QTimer;
  auto tries = std::make_shared<int>(0);
  QObject::connect(timer, &QTimer::timeout, [timer, tries, under, answer] {
    auto* m = qobject_cast<QDialog*>(QApplication::activeModalWidget());
    if (m && m != under) {
      timer->stop();
      timer->deleteLater();
      answer(m);
      if (m->isVisible()) m->reject();
    } else if (++*tries > 100) {
      timer->stop();
      timer->deleteLater();
    }
  });
  timer->start(50);
}

/// Types `path` into a file dialog's name field (selectFile with a whole path is taken
/// asynchronously, once the dialog has listed the folder).
void chooseFile(QFileDialog* f, const std::string& path) {
  auto* name = f->findChild<QLineEdit*>("fileNameEdit");
  ASSERT_NE(name, nullptr);
  name->setText(QString::fromStdString(path));
}

/// Sets the VIREN_HID_REPLAY for the windows made while it lives.
struct ReplayEnv {
  explicit ReplayEnv(const std::string& file) { setenv("VIREN_HID_REPLAY", file.c_str(), 1); }
  ~ReplayEnv() { unsetenv("VIREN_HID_REPLAY"); }
};

class InputGui : public test::WorkstationSuite {
 protected:
  static void SetUpTestSuite() { setUpSuite("gui_input"); }
};

// Combined-format reports: report 1, six little-endian int16 (tx ty tz rx ry rz).
constexpr const char* kForward = "01 00 00 a2 fe 00 00 00 00 00 00 00 00";  // ty = -350
constexpr const char* kBack = "01 00 00 5e 01 00 00 00 00 00 00 00 00";     // ty = +350

}  // namespace

TEST_F(InputGui, TheDeviceFliesTheCameraAlongThePathAndStopsWhenItVanishes) {
  for (const char* name : {"input", "rendering"}) {
    const PluginSpec* spec = plugins->plugin(name);
    ASSERT_NE(spec, nullptr) << name;
    ASSERT_EQ(spec->state, PluginState::Running) << spec->errorString.toStdString();
  }
  const test::StenosisTube tube;
  const std::string ctPath = (dir / "tube.nrrd").string();
  writeVolume(modules->writers, *tube.ct, ctPath, nullProgress().range());
  // Attached at once; pushing forward 2.5 s; gone 1.5 s; again.
  const std::string script =
      writeScript(dir, "flight.replay",
                  std::string("attach 256f:c635 fake0 SpaceMouse Compact\nwait 700\n") + kForward +
                      "\nwait 2500\ndetach fake0\nwait 1500\nloop\n");
  ReplayEnv env(script);
  QElapsedTimer clock;
  clock.start();
  MainWindow w(*modules, *plugins, {false, false});
  StatusLog log;
  log.attach(w, clock);
  w.resize(1100, 760);
  w.show();
  // The device plugged in before the window was made is said within two seconds.
  ASSERT_TRUE(waitFor([&] { return log.find("connected") >= 0; }, 3000));
  const auto& first = log.messages[size_t(log.find("connected"))];
  EXPECT_TRUE(first.second.contains("SpaceMouse Compact")) << first.second.toStdString();
  std::cout << "measured: connected said " << first.first << " ms after the window began\n";
  EXPECT_LE(first.first, 2000);

  ASSERT_TRUE(w.layouts().applyPreset("Endoscopy"));
  ASSERT_TRUE(test::openAndWait(w, QString::fromStdString(ctPath)).first);
  PathData pd = test::StenosisTube::path();
  pd.lumenId = w.study().addItem(std::make_shared<LumenItem>(tube.lumen, LumenParameters{}));
  const ItemId pathId = w.study().addItem(std::make_shared<PathItem>(std::move(pd)));
  test::waitIdle(w);
  auto* view = w.findChild<QOpenGLWidget*>("EndoscopicView");
  ASSERT_NE(view, nullptr);
  QObject* nav = view->property("navigation").value<QObject*>();
  ASSERT_NE(nav, nullptr);
  ASSERT_TRUE(waitFor([&] { return nav->property("prepared").toBool(); }));
  const NavigationPosition& position = w.viewer().navigation();

  // A cycle from its start: gone, then plugged in again.
  const int gone = [&] {
    const size_t from = log.messages.size();
    EXPECT_TRUE(waitFor([&] { return log.find("disconnected", from) >= 0; }, 6000));
    return log.find("disconnected", from);
  }();
  ASSERT_GE(gone, 0);
  QMetaObject::invokeMethod(nav, "jumpTo", Q_ARG(double, 10.0));
  QTest::qWait(100);
  ASSERT_EQ(position.pathId(), pathId);
  const double rest = position.arcLengthMm();
  EXPECT_NEAR(rest, 10, 0.5);
  QTest::qWait(300);
  EXPECT_NEAR(position.arcLengthMm(), rest, 1e-6);  // unplugged: nothing moves the camera
  int back = -1;
  ASSERT_TRUE(waitFor(
      [&] {
        back = log.find(" connected", size_t(gone) + 1);
        return back >= 0;
      },
      4000));
  // Pushing forward: the camera flies along the path (20 mm/s, the default profile).
  ASSERT_TRUE(waitFor([&] { return position.arcLengthMm() > rest + 1; }, 2000));
  const double s0 = position.arcLengthMm();
  QElapsedTimer t;
  t.start();
  QTest::qWait(1000);
  const double s1 = position.arcLengthMm();
  const double speed = (s1 - s0) / (t.elapsed() / 1000.0);
  std::cout << "measured: the camera flew " << speed << " mm/s along the path\n";
  EXPECT_GT(speed, 10) << s0 << " -> " << s1;
  EXPECT_LT(speed, 25) << s0 << " -> " << s1;
  EXPECT_GT(nav->property("pathPosition").toDouble(), s0);
  // Unplugged mid-flight: said, and the camera stops where it is.
  const size_t from = log.messages.size();
  ASSERT_TRUE(waitFor([&] { return log.find("disconnected", from) >= 0; }, 3000));
  const int gone2 = log.find("disconnected", from);
  // Attached 3.2 s in the script (0.7 s, then pushing 2.5 s): the messages are that far apart,
  // each within a scan period (500 ms) and a tick of its event, more under load (two GUI tests
  // at once on two cores).
  EXPECT_NEAR(log.messages[size_t(gone2)].first - log.messages[size_t(back)].first, 3200, 1000);
  std::cout << "measured: connected to disconnected "
            << log.messages[size_t(gone2)].first - log.messages[size_t(back)].first
            << " ms (3200 in the script)\n";
  const double s2 = position.arcLengthMm();
  QTest::qWait(400);
  EXPECT_NEAR(position.arcLengthMm(), s2, 1e-6);
}

TEST_F(InputGui, TheSettingsDialogShowsTheAxesLiveFindsKeyConflictsAndKeepsProfiles) {
  // The axes alternate between full forward and full back every 400 ms (a minute's worth).
  std::string text = "attach 256f:c635 fake0 SpaceMouse Compact\nwait 700\n";
  for (int i = 0; i < 75; ++i)
    text += std::string(kForward) + "\nwait 400\n" + kBack + "\nwait 400\n";
  ReplayEnv env(writeScript(dir, "axes.replay", text));
  MainWindow w(*modules, *plugins, {false, false});
  w.show();
  KeyBindings* bindings = w.uiContext().keyBindings;
  ASSERT_NE(bindings, nullptr);
  // Two commands of our own beside whatever the window registered.
  bindings->add(
      {"test.input.a", "Test command A", KeyBindings::kApplication, {QKeySequence("Ctrl+Alt+J")}});
  bindings->add({"test.input.b",
                 "Test command B",
                 KeyBindings::kEndoscopicView,
                 {QKeySequence("Ctrl+Alt+K")}});
  ASSERT_TRUE(bindings->conflicts().empty());
  QAction* action = test::findAction(&w, "Input Settings...");
  ASSERT_NE(action, nullptr);
  const std::string exported = (dir / "mine.input.json").string();
  const std::string bad = writeScript(dir, "bad.input.json",
                                      "{\"format\": \"viren-input-profile\", \"version\": 1, "
                                      "\"max_speed_mm_per_s\": 900}");
  test::withDialog(action, [&](QDialog* d) {
    EXPECT_EQ(d->objectName(), "InputDialog");
    // Fits a 1366 x 768 screen with the window's decorations.
    EXPECT_LE(d->frameGeometry().width(), 1366);
    EXPECT_LE(d->frameGeometry().height(), 740);
    EXPECT_LE(d->minimumSizeHint().height(), 700);
    auto* table = d->findChild<QTableWidget*>("InputDeviceTable");
    ASSERT_TRUE(
        waitFor([&] { return table->item(0, 4) && table->item(0, 4)->text() == "open"; }, 3000));
    EXPECT_EQ(table->item(0, 0)->text(), "SpaceMouse Compact");
    EXPECT_EQ(table->item(0, 1)->text(), "256f:c635");
    EXPECT_EQ(table->item(0, 2)->text(), "combined");
    // The bars follow the replay: ty full one way, then the other; processed likewise, with the
    // sign the default profile gives (device y points towards the user: pushing away, negative
    // y, is forward, positive).
    auto* raw = d->findChild<QWidget*>("InputRawBar_ty");
    auto* processed = d->findChild<QWidget*>("InputAxisBar_ty");
    ASSERT_TRUE(raw && processed);
    auto value = [](QWidget* b) { return b->property("value").toDouble(); };
    ASSERT_TRUE(waitFor([&] { return value(raw) < -0.99; }, 3000));
    EXPECT_GT(value(processed), 0.99);
    ASSERT_TRUE(waitFor([&] { return value(raw) > 0.99; }, 3000));
    EXPECT_LT(value(processed), -0.99);
    // A sensitivity changed applies at once.
    auto* sensitivity = d->findChild<QDoubleSpinBox*>("InputSensitivity_ty");
    ASSERT_NE(sensitivity, nullptr);
    sensitivity->setValue(0.5);
    ASSERT_TRUE(waitFor([&] { return std::abs(value(processed)) > 0.4; }, 3000));
    QTest::qWait(300);
    EXPECT_LE(std::abs(value(processed)), 0.5 + 1e-9);
    EXPECT_GT(std::abs(value(raw)), 0.99);

    // Keys: B given A's key is a conflict, said in red with both named; OK and Apply wait.
    auto* tabs = d->findChild<QTabWidget*>("InputTabs");
    tabs->setCurrentIndex(3);
    auto* keys = d->findChild<QTableWidget*>("InputKeyTable");
    ASSERT_NE(keys, nullptr);
    int rowB = -1;
    for (int r = 0; r < keys->rowCount(); ++r)
      if (keys->item(r, 0)->data(Qt::UserRole).toString() == "test.input.b") rowB = r;
    ASSERT_GE(rowB, 0);
    keys->setCurrentCell(rowB, 1);
    auto* edit = d->findChild<QKeySequenceEdit*>("InputKeyEdit1");
    ASSERT_EQ(edit->keySequence(), QKeySequence("Ctrl+Alt+K"));
    edit->setKeySequence(QKeySequence("Ctrl+Alt+J"));
    QMetaObject::invokeMethod(edit, "editingFinished");
    auto* conflicts = d->findChild<QLabel*>("InputKeyConflicts");
    EXPECT_TRUE(conflicts->isVisible());
    EXPECT_TRUE(conflicts->text().contains("Test command A")) << conflicts->text().toStdString();
    EXPECT_TRUE(conflicts->text().contains("Test command B"));
    EXPECT_EQ(keys->item(rowB, 1)->foreground().color(), QColor(0xc0, 0, 0));
    auto* box = d->findChild<QDialogButtonBox*>();
    EXPECT_FALSE(box->button(QDialogButtonBox::Ok)->isEnabled());
    EXPECT_FALSE(box->button(QDialogButtonBox::Apply)->isEnabled());
    EXPECT_TRUE(d->findChild<QLabel*>("InputApplyBlocked")->isVisible());
    EXPECT_EQ(bindings->keys("test.input.b"), QList<QKeySequence>{QKeySequence("Ctrl+Alt+K")});
    // Another key: no conflict, Apply sets it.
    edit->setKeySequence(QKeySequence("Ctrl+Alt+L"));
    QMetaObject::invokeMethod(edit, "editingFinished");
    EXPECT_FALSE(conflicts->isVisible());
    ASSERT_TRUE(box->button(QDialogButtonBox::Apply)->isEnabled());
    QTest::mouseClick(box->button(QDialogButtonBox::Apply), Qt::LeftButton);
    EXPECT_EQ(bindings->keys("test.input.b"), QList<QKeySequence>{QKeySequence("Ctrl+Alt+L")});

    // Export, reset, import: the settings come back; a bad file changes nothing.
    tabs->setCurrentIndex(4);
    auto* maxSpeed = d->findChild<QDoubleSpinBox*>("InputMaxSpeed");
    // The button rows are rebuilt with each profile loaded (and device plugged): looked up anew.
    auto button1 = [d] { return d->findChild<QComboBox*>("InputButton_1"); };
    ASSERT_TRUE(maxSpeed && button1());
    maxSpeed->setValue(33);
    button1()->setCurrentIndex(button1()->findData("mark-finding"));
    whenModal(d, [&](QDialog* m) {
      auto* f = qobject_cast<QFileDialog*>(m);
      ASSERT_NE(f, nullptr);
      chooseFile(f, exported);
      m->accept();  // QFileDialog::accept, through the public QDialog one
    });
    d->findChild<QPushButton*>("InputProfileExport")->click();
    ASSERT_TRUE(std::filesystem::exists(exported));
    {
      // The applied key is in the profile (the commands whose keys differ from the defaults).
      const input::InputProfile written =
          input::profileFromJson((std::stringstream() << std::ifstream(exported).rdbuf()).str());
      EXPECT_EQ(written.maxSpeedMmPerS, 33);
      EXPECT_EQ(written.keys.at("test.input.b"), std::vector<std::string>{"Ctrl+Alt+L"});
      EXPECT_EQ(written.keys.count("test.input.a"), 0u);
    }
    d->findChild<QPushButton*>("InputProfileReset")->click();
    EXPECT_EQ(maxSpeed->value(), 20);
    EXPECT_EQ(sensitivity->value(), 1);
    EXPECT_EQ(button1()->currentData().toString(), "reverse");
    QString said;
    whenModal(d, [&](QDialog* m) {
      auto* f = qobject_cast<QFileDialog*>(m);
      ASSERT_NE(f, nullptr);
      chooseFile(f, bad);
      m->accept();  // QFileDialog::accept, through the public QDialog one
      whenModal(d, [&](QDialog* box) {
        if (auto* mb = qobject_cast<QMessageBox*>(box)) said = mb->text();
      });
    });
    d->findChild<QPushButton*>("InputProfileImport")->click();
    ASSERT_TRUE(waitFor([&] { return !said.isEmpty(); }, 3000));
    EXPECT_TRUE(said.contains("max_speed_mm_per_s")) << said.toStdString();
    EXPECT_EQ(maxSpeed->value(), 20);
    whenModal(d, [&](QDialog* m) {
      auto* f = qobject_cast<QFileDialog*>(m);
      ASSERT_NE(f, nullptr);
      chooseFile(f, exported);
      m->accept();  // QFileDialog::accept, through the public QDialog one
    });
    d->findChild<QPushButton*>("InputProfileImport")->click();
    EXPECT_EQ(maxSpeed->value(), 33);
    EXPECT_EQ(sensitivity->value(), 0.5);
    EXPECT_EQ(button1()->currentData().toString(), "mark-finding");
    // Save as... keeps it under a name, Delete forgets it.
    auto* list = d->findChild<QListWidget*>("InputProfileList");
    ASSERT_NE(list, nullptr);
    EXPECT_EQ(list->count(), 0);
    whenModal(d, [](QDialog* m) {
      auto* ask = qobject_cast<QInputDialog*>(m);
      ASSERT_NE(ask, nullptr);
      ask->setTextValue("Mine");
      m->accept();
    });
    d->findChild<QPushButton*>("InputProfileSave")->click();
    ASSERT_EQ(list->count(), 1);
    EXPECT_EQ(list->item(0)->text(), "Mine");
    EXPECT_EQ(d->findChild<QLabel*>("InputProfileName")->text(), "Profile: Mine");
    list->setCurrentRow(0);
    d->findChild<QPushButton*>("InputProfileDelete")->click();
    EXPECT_EQ(list->count(), 0);
    // The imported keys: B as applied.
    tabs->setCurrentIndex(3);
    keys->setCurrentCell(rowB, 1);
    EXPECT_EQ(edit->keySequence(), QKeySequence("Ctrl+Alt+L"));
    // Cancel: the profile and keys of the last Apply (B's new key, the sensitivity 0.5 live).
    d->reject();
  });
  EXPECT_EQ(bindings->keys("test.input.b"), QList<QKeySequence>{QKeySequence("Ctrl+Alt+L")});
  // Reopened: the settings of the last Apply.
  test::withDialog(action, [&](QDialog* d) {
    EXPECT_EQ(d->findChild<QDoubleSpinBox*>("InputMaxSpeed")->value(), 20);
    EXPECT_EQ(d->findChild<QDoubleSpinBox*>("InputSensitivity_ty")->value(), 0.5);
    d->findChild<QDoubleSpinBox*>("InputMaxSpeed")->setValue(40);
    d->reject();
  });
  test::withDialog(action, [&](QDialog* d) {
    EXPECT_EQ(d->findChild<QDoubleSpinBox*>("InputMaxSpeed")->value(), 20);  // cancelled
    d->reject();
  });
}

TEST_F(InputGui, TheDevicesPageMatchesItsBaseline) {
  // A fixed state: tx +175, ty -350, rz +50 (no button: button 0 would start the autopilot,
  // which without a path says so in a message box).
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir);  // the backend's name shows the script's relative path
  writeScript(dir, "fixed.replay",
              "attach 256f:c635 fake0 SpaceMouse Compact\nwait 700\n"
              "01 af 00 a2 fe 00 00 00 00 00 00 32 00\n");
  ReplayEnv env("fixed.replay");
  MainWindow w(*modules, *plugins, {false, false});
  std::filesystem::current_path(cwd);
  w.show();
  QAction* action = test::findAction(&w, "Input Settings...");
  ASSERT_NE(action, nullptr);
  test::withDialog(action, [&](QDialog* d) {
    ASSERT_EQ(d->objectName(), "InputDialog")
        << d->metaObject()->className() << ": "
        << (qobject_cast<QMessageBox*>(d) ? qobject_cast<QMessageBox*>(d)->text().toStdString()
                                          : std::string());
    d->resize(900, 600);
    auto* held = d->findChild<QLabel*>("InputButtonsHeld");
    auto* tx = d->findChild<QWidget*>("InputRawBar_tx");
    ASSERT_TRUE(held && tx);
    ASSERT_TRUE(waitFor([&] { return tx->property("value").toDouble() == 0.5; }, 3000));
    QTest::qWait(200);
    EXPECT_EQ(held->text(), "Buttons held: none");
    const std::string msg =
        test::checkBaseline(d->grab().toImage(), "input_dialog_devices", 40, 0.04);
    EXPECT_TRUE(msg.empty()) << msg;
    // The other pages, for a look (not compared: the Keys page lists what the window registers).
    auto* tabs = d->findChild<QTabWidget*>("InputTabs");
    for (int i = 1; i < tabs->count(); ++i) {
      tabs->setCurrentIndex(i);
      QTest::qWait(50);
      d->grab().save(QString(VIREN_BINARY_DIR) + "/tests/output/input_dialog_" +
                     tabs->tabText(i).toLower() + ".png");
    }
  });
}
