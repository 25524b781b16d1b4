#pragma once
/// \file JobProgressBar.h
/// The look of a background job's progress bar (the main window's status bar, the endoscopic
/// pane's preparation): a solid bar with the percentage, which reads 100 % only when the work
/// is done, and for a stage that cannot say how far it is (Progress::setBusy) a block moving to
/// and fro. Not the platform's busy look: Qt's Fusion style fills the whole bar with stripes,
/// which reads as "done".

#include <QProgressBar>
#include <algorithm>

namespace viren {

/// Styles `bar` (once, after creating it) and gives it the range 0..1000. It stays as tall as
/// the platform's bar (a status bar is as tall as its tallest widget, shown or not).
inline void styleJobProgressBar(QProgressBar* bar) {
  const int height = bar->sizeHint().height();
  bar->setMaximumHeight(height);
  bar->setStyleSheet(
      "QProgressBar { border: 1px solid palette(mid); border-radius: 3px;"
      " background: palette(base); text-align: center; }"
      "QProgressBar::chunk { background: palette(highlight); border-radius: 2px; }");
  bar->setRange(0, 1000);
}

/// Shows `fraction` (0..1, truncated to 0.1 %, so 99.95 % reads 99 %), or the moving block when
/// `busy`.
inline void showJobFraction(QProgressBar* bar, double fraction, bool busy) {
  if (busy) {
    bar->setRange(0, 0);
    return;
  }
  bar->setRange(0, 1000);
  bar->setValue(static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 1000));
}

}  // namespace viren
