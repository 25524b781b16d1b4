// GoogleTest main with a QApplication for widget tests; a VTK error or warning fails the test that
// caused it.
#include <gtest/gtest.h>

#include <QApplication>
#include <QFile>
#include <QSettings>
#include <QStandardPaths>
#include <string>

#include "VtkMessageCheck.h"

int main(int argc, char** argv) {
  // Listing tests (gtest_discover_tests at build time) needs no display.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--gtest_list_tests") qputenv("QT_QPA_PLATFORM", "offscreen");
  // Keep the user's real settings out of tests.
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  Q_INIT_RESOURCE(viren);
  QApplication::setOrganizationName("VirEnTest");
  // One settings file per process: ctest runs each test case as its own process, two at a time,
  // and a case that saves the layout and reads it back (Workstation.LayoutPresetsAndRestore)
  // failed when another case wrote the shared file between its two windows.
  QApplication::setApplicationName(QString("GuiTests-%1").arg(QCoreApplication::applicationPid()));
  ::testing::InitGoogleTest(&argc, argv);
  auto* vtkMessages = viren::test::installVtkMessageCheck();
  const int rc = viren::test::checkVtkMessagesAfterTests(vtkMessages, RUN_ALL_TESTS());
  QFile::remove(QSettings().fileName());
  return rc;
}
