#include "FindingDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QPlainTextEdit>
#include <QRadioButton>
#include <QVBoxLayout>

namespace viren {

FindingDialog::FindingDialog(const FindingData& finding, const QStringList& categories,
                             const std::vector<RulerChoice>& rulers, QWidget* parent)
    : QDialog(parent), data_(finding), rulers_(rulers) {
  setObjectName("FindingDialog");
  setWindowTitle(tr("Edit finding"));
  auto* form = new QFormLayout;
  category_ = new QComboBox(this);
  category_->setObjectName("FindingCategory");
  category_->setEditable(true);  // a category outside the list is accepted
  category_->addItems(categories);
  const QString current = QString::fromStdString(finding.category);
  if (category_->findText(current) < 0) category_->addItem(current);
  category_->setCurrentText(current);
  form->addRow(tr("Category"), category_);

  typed_ = new QRadioButton(tr("Typed"), this);
  linked_ = new QRadioButton(tr("Linked ruler"), this);
  size_ = new QDoubleSpinBox(this);
  size_->setObjectName("FindingSize");
  size_->setRange(0, 1000);
  size_->setDecimals(1);
  size_->setSuffix(tr(" mm"));
  size_->setSpecialValueText(tr("none"));
  size_->setValue(finding.sizeMm);
  ruler_ = new QComboBox(this);
  ruler_->setObjectName("FindingRuler");
  for (const RulerChoice& r : rulers_)
    ruler_->addItem(tr("%1 (%2 mm)").arg(r.name).arg(r.lengthMm, 0, 'f', 1),
                    QVariant::fromValue<qulonglong>(r.id));
  linked_->setEnabled(!rulers_.empty());
  if (rulers_.empty()) linked_->setToolTip(tr("The study has no ruler"));
  int rulerIndex = ruler_->findData(QVariant::fromValue<qulonglong>(finding.sizeRulerId));
  (rulerIndex >= 0 ? linked_ : typed_)->setChecked(true);
  if (rulerIndex >= 0) ruler_->setCurrentIndex(rulerIndex);
  auto sync = [this] {
    size_->setEnabled(typed_->isChecked());
    ruler_->setEnabled(linked_->isChecked());
  };
  connect(typed_, &QRadioButton::toggled, this, sync);
  sync();
  auto* sizeRow = new QVBoxLayout;
  auto* typedRow = new QHBoxLayout;
  typedRow->addWidget(typed_);
  typedRow->addWidget(size_, 1);
  auto* linkedRow = new QHBoxLayout;
  linkedRow->addWidget(linked_);
  linkedRow->addWidget(ruler_, 1);
  sizeRow->addLayout(typedRow);
  sizeRow->addLayout(linkedRow);
  form->addRow(tr("Size"), sizeRow);

  confidence_ = new QComboBox(this);
  confidence_->setObjectName("FindingConfidence");
  for (auto c : {FindingConfidence::Unspecified, FindingConfidence::Low, FindingConfidence::Medium,
                 FindingConfidence::High})
    confidence_->addItem(QString::fromStdString(confidenceName(c)), static_cast<int>(c));
  confidence_->setCurrentIndex(confidence_->findData(static_cast<int>(finding.confidence)));
  form->addRow(tr("Confidence"), confidence_);
  note_ = new QPlainTextEdit(QString::fromStdString(finding.note), this);
  note_->setObjectName("FindingNote");
  note_->setTabChangesFocus(true);
  form->addRow(tr("Note"), note_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(buttons);
}

FindingData FindingDialog::result() const {
  FindingData d = data_;
  const QString category = category_->currentText().trimmed();
  if (!category.isEmpty()) d.category = category.toStdString();
  if (linked_->isChecked() && ruler_->currentIndex() >= 0) {
    d.sizeRulerId = ruler_->currentData().toULongLong();
  } else {
    d.sizeRulerId = 0;
    d.sizeMm = size_->value();
  }
  d.confidence = static_cast<FindingConfidence>(confidence_->currentData().toInt());
  d.note = note_->toPlainText().toStdString();
  return d;
}

}  // namespace viren
