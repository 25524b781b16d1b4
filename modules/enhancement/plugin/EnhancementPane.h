#pragma once
/// \file EnhancementPane.h
/// Enhancement filters with their parameters, a live before/after preview of the current axial
/// slice, and Apply, which makes a new derived volume (the original is kept, provenance
/// recorded) in a background job with progress and cancel.

#include <QImage>
#include <QTimer>
#include <QWidget>
#include <map>
#include <string>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QLabel;

namespace viren {

struct UiContext;

class EnhancementPane : public QWidget {
  Q_OBJECT
 public:
  EnhancementPane(UiContext& ui, QWidget* parent = nullptr);
  /// Current filter name and parameters.
  std::string filterName() const;
  std::map<std::string, double> parameters() const;
  /// Applies the filter to the active volume (what the Apply button does).
  void apply();
  /// Recomputes the preview now (normally debounced after each change).
  void updatePreview();

 private:
  void rebuildParameters();
  UiContext& ui_;
  QComboBox* filter_;
  QLabel* help_;
  QFormLayout* paramsForm_;
  std::map<std::string, QDoubleSpinBox*> params_;
  QCheckBox* preview_;
  QLabel* before_;
  QLabel* after_;
  QLabel* previewInfo_;
  QTimer debounce_;
};

}  // namespace viren
