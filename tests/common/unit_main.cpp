// GoogleTest main of the unit and offscreen-rendering tests (instead of GTest::gtest_main): a VTK
// error or warning fails the test that caused it.
#include <gtest/gtest.h>

#include "VtkMessageCheck.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  auto* vtkMessages = viren::test::installVtkMessageCheck();
  return viren::test::checkVtkMessagesAfterTests(vtkMessages, RUN_ALL_TESTS());
}
