// The test harness's VTK message check (tests/common/VtkMessageCheck.h), which every test main
// installs: VTK errors and warnings of objects nobody observes are recorded with their text, and
// an expected message is counted instead.
#include <gtest/gtest.h>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkObject.h>

#include <string>
#include <vector>

#include "VtkMessageCheck.h"

using viren::test::RecordingOutputWindow;

TEST(VtkMessageCheck, ErrorsAndWarningsAreRecordedWithTheirText) {
  RecordingOutputWindow* window = RecordingOutputWindow::installed();
  ASSERT_NE(window, nullptr) << "the test main did not install the check";
  ASSERT_TRUE(window->take().empty());
  vtkNew<vtkImageData> image;
  vtkErrorWithObjectMacro(image, "a deliberate error");
  vtkWarningWithObjectMacro(image, "a deliberate warning");
  vtkGenericWarningMacro("a deliberate generic warning");
  // Taken here, so that the listener does not fail this test with them.
  const std::vector<std::string> messages = window->take();
  ASSERT_EQ(messages.size(), 3u);
  EXPECT_NE(messages[0].find("VTK error"), std::string::npos) << messages[0];
  EXPECT_NE(messages[0].find("a deliberate error"), std::string::npos) << messages[0];
  EXPECT_NE(messages[1].find("VTK warning"), std::string::npos) << messages[1];
  EXPECT_NE(messages[1].find("a deliberate warning"), std::string::npos) << messages[1];
  EXPECT_NE(messages[2].find("a deliberate generic warning"), std::string::npos) << messages[2];
}

TEST(VtkMessageCheck, AnExpectedMessageIsCountedNotRecorded) {
  RecordingOutputWindow* window = RecordingOutputWindow::installed();
  ASSERT_NE(window, nullptr);
  vtkNew<vtkImageData> image;
  {
    const viren::test::ExpectVtkMessage expected("an expected error");
    vtkErrorWithObjectMacro(image, "an expected error, twice");
    vtkErrorWithObjectMacro(image, "an expected error, twice");
  }
  EXPECT_TRUE(window->take().empty());
  // Out of its scope the same text is a failure again.
  vtkErrorWithObjectMacro(image, "an expected error, no longer");
  EXPECT_EQ(window->take().size(), 1u);
}
