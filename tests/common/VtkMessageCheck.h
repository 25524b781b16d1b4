// VTK errors and warnings fail the test that caused them (as 3D Slicer's tests do), instead of
// being silenced globally or scrolling by in the log. The test mains call
// viren::test::installVtkMessageCheck() once, before RUN_ALL_TESTS(); a test that feeds VTK a
// broken file on purpose declares the message it expects with ExpectVtkMessage.
#pragma once

#include <gtest/gtest.h>

#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <iostream>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace viren::test {

/// The process-wide VTK output window while tests run: errors and warnings are recorded (and
/// still printed on stderr, so the log shows them where they happened); plain and debug text is
/// printed only. VTK may report from its worker threads (SMP filters), hence the mutex.
class RecordingOutputWindow : public vtkOutputWindow {
 public:
  vtkTypeMacro(RecordingOutputWindow, vtkOutputWindow);
  // vtkStandardNewMacro's body, inline: this header is included by several test mains.
  static RecordingOutputWindow* New() {
    auto* window = new RecordingOutputWindow;
    window->InitializeObjectBase();
    return window;
  }

  void DisplayErrorText(const char* text) override {
    record("error", text);
    vtkOutputWindow::DisplayErrorText(text);
  }
  void DisplayWarningText(const char* text) override {
    record("warning", text);
    vtkOutputWindow::DisplayWarningText(text);
  }
  void DisplayGenericWarningText(const char* text) override {
    record("warning", text);
    vtkOutputWindow::DisplayGenericWarningText(text);
  }

  /// The window installed by installVtkMessageCheck(), or null.
  static RecordingOutputWindow*& installed() {
    static RecordingOutputWindow* window = nullptr;
    return window;
  }

  /// While `text` is expected (ExpectVtkMessage), messages containing it are counted, not
  /// recorded.
  void expect(const std::string& text) {
    const std::lock_guard<std::mutex> lock(mutex_);
    expected_.push_back({text, 0});
  }
  /// Stops expecting `text`; returns how many messages contained it.
  int unexpect(const std::string& text) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = expected_.begin(); it != expected_.end(); ++it)
      if (it->first == text) {
        const int seen = it->second;
        expected_.erase(it);
        return seen;
      }
    return 0;
  }

  /// The messages recorded since the last call, oldest first.
  std::vector<std::string> take() {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> out;
    out.swap(messages_);
    return out;
  }

 private:
  RecordingOutputWindow() { SetDisplayModeToAlwaysStdErr(); }

  void record(const char* kind, const char* text) {
    const std::string message = text ? text : "";
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [text, seen] : expected_)
      if (message.find(text) != std::string::npos) {
        ++seen;
        return;
      }
    messages_.push_back(std::string("VTK ") + kind + ": " + message);
  }

  std::mutex mutex_;
  std::vector<std::string> messages_;
  std::vector<std::pair<std::string, int>> expected_;
};

/// Fails the test that just ended with every VTK error or warning reported since the previous
/// test ended (a test suite's SetUp counts towards its first test). GoogleTest allows failures
/// from OnTestEnd; they count for the test that is ending.
class VtkMessageListener : public ::testing::EmptyTestEventListener {
 public:
  explicit VtkMessageListener(RecordingOutputWindow* window) : window_(window) {}
  void OnTestEnd(const ::testing::TestInfo&) override {
    for (const std::string& message : window_->take()) ADD_FAILURE() << message;
  }

 private:
  RecordingOutputWindow* window_;
};

/// Installs the recording output window and the listener. Returns the window, for
/// checkVtkMessagesAfterTests().
inline RecordingOutputWindow* installVtkMessageCheck() {
  static vtkSmartPointer<RecordingOutputWindow> window =
      vtkSmartPointer<RecordingOutputWindow>::New();
  vtkOutputWindow::SetInstance(window);
  RecordingOutputWindow::installed() = window;
  // The listener list takes ownership.
  ::testing::UnitTest::GetInstance()->listeners().Append(new VtkMessageListener(window));
  return window;
}

/// In its scope, VTK errors and warnings containing `text` are expected instead of failures, and
/// the test fails if none came (so the expectation cannot outlive its cause). For a message VTK
/// reports from an object the code under test cannot observe (one created inside a reader's
/// Update). Without an installed window (a main without the check) it does nothing.
class ExpectVtkMessage {
 public:
  explicit ExpectVtkMessage(std::string text) : text_(std::move(text)) {
    if (auto* window = RecordingOutputWindow::installed()) window->expect(text_);
  }
  ~ExpectVtkMessage() {
    if (auto* window = RecordingOutputWindow::installed()) {
      EXPECT_GT(window->unexpect(text_), 0) << "VTK did not report the expected '" << text_ << "'";
    }
  }
  ExpectVtkMessage(const ExpectVtkMessage&) = delete;
  ExpectVtkMessage& operator=(const ExpectVtkMessage&) = delete;

 private:
  std::string text_;
};

/// The exit code of a test main: RUN_ALL_TESTS()'s result, or 1 when VTK reported an error or
/// warning after the last test (a test suite's TearDown, the end of the program's work).
inline int checkVtkMessagesAfterTests(RecordingOutputWindow* window, int testsResult) {
  const std::vector<std::string> late = window->take();
  for (const std::string& message : late)
    std::cerr << "error: reported after the last test: " << message << '\n';
  return late.empty() ? testsResult : 1;
}

}  // namespace viren::test
