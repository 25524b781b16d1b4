#pragma once
/// \file FindingDialog.h
/// The edit dialog of a finding: category (the configured list, editable), size typed in mm or
/// linked to a ruler of the study, confidence, note. result() is the finding with the changes;
/// the caller applies it as one FindingEditCommand.

#include <QDialog>
#include <vector>

#include "FindingsPresenter.h"

class QComboBox;
class QDoubleSpinBox;
class QPlainTextEdit;
class QRadioButton;

namespace viren {

class FindingDialog : public QDialog {
  Q_OBJECT
 public:
  FindingDialog(const FindingData& finding, const QStringList& categories,
                const std::vector<RulerChoice>& rulers, QWidget* parent = nullptr);
  FindingData result() const;

 private:
  FindingData data_;
  std::vector<RulerChoice> rulers_;
  QComboBox* category_ = nullptr;
  QRadioButton* typed_ = nullptr;
  QRadioButton* linked_ = nullptr;
  QDoubleSpinBox* size_ = nullptr;
  QComboBox* ruler_ = nullptr;
  QComboBox* confidence_ = nullptr;
  QPlainTextEdit* note_ = nullptr;
};

}  // namespace viren
