// GoogleTest main with a QApplication for widget tests; a VTK error or warning fails the test that
// caused it.
#include <gtest/gtest.h>

#include <QApplication>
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
  QApplication::setApplicationName("GuiTests");
  ::testing::InitGoogleTest(&argc, argv);
  auto* vtkMessages = viren::test::installVtkMessageCheck();
  return viren::test::checkVtkMessagesAfterTests(vtkMessages, RUN_ALL_TESTS());
}
