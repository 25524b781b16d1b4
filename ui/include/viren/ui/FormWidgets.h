#pragma once
/// \file FormWidgets.h
/// Small builders for the module panes' option forms.

#include <QBoxLayout>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QString>
#include <QStringList>
#include <algorithm>
#include <utility>
#include <vector>

#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"

namespace viren {

/// A spin box over [lo, hi] with the given step, decimals and unit suffix (e.g. " mm").
inline QDoubleSpinBox* doubleSpinBox(double lo, double hi, double value, double step,
                                     const QString& suffix, int decimals = 0) {
  auto* s = new QDoubleSpinBox;
  s->setRange(lo, hi);
  s->setDecimals(decimals);
  s->setSingleStep(step);
  s->setValue(value);
  s->setSuffix(suffix);
  return s;
}

/// An integer spin box over [lo, hi] with a unit suffix (e.g. " px").
inline QSpinBox* intSpinBox(int lo, int hi, int value, const QString& suffix) {
  auto* s = new QSpinBox;
  s->setRange(lo, hi);
  s->setValue(value);
  s->setSuffix(suffix);
  return s;
}

/// Asks for a file to write whose extension picks its format (a mesh, a video): `filters` are
/// (file dialog filter, ".ext") pairs. The filter of the extension `current` ends in is
/// preselected; the dialog starts at `current`, or at `fallback` when it is empty; the chosen
/// filter's extension is appended when the user typed none. Empty when canceled.
inline QString saveFileByExtension(QWidget* parent, const QString& title, const QString& current,
                                   const QString& fallback,
                                   const std::vector<std::pair<QString, QString>>& filters) {
  QStringList names;
  for (const auto& f : filters) names << f.first;
  QString selected = names.value(0);
  for (const auto& f : filters)
    if (current.endsWith(f.second, Qt::CaseInsensitive)) selected = f.first;
  QString file = QFileDialog::getSaveFileName(parent, title, current.isEmpty() ? fallback : current,
                                              names.join(";;"), &selected);
  if (file.isEmpty()) return file;
  bool known = false;
  for (const auto& f : filters) known |= file.endsWith(f.second, Qt::CaseInsensitive);
  if (!known)  // no extension typed: the chosen filter's
    for (const auto& f : filters)
      if (f.first == selected) file += f.second;
  return file;
}

/// The end of an export dialog (the surface's, the video's), added to `outer`: an "Output" group
/// with the file field (`file`, `toolTip`) and Browse..., the word-wrapped status line, and
/// Export / Cancel wired to the dialog's accept() / reject(). The widgets are named `prefix` +
/// "FileEdit", "BrowseButton", "DialogStatus", "DialogButtons" (for tests).
struct ExportDialogEnd {
  QLineEdit* file;
  QPushButton* browse;
  QLabel* status;
  QDialogButtonBox* buttons;
};
inline ExportDialogEnd addExportDialogEnd(QDialog* dialog, QBoxLayout* outer, const QString& prefix,
                                          const QString& file, const QString& toolTip) {
  ExportDialogEnd end{};
  auto* outBox = new QGroupBox(QObject::tr("Output"));
  auto* outForm = new QFormLayout(outBox);
  end.file = new QLineEdit(file);
  end.file->setObjectName(prefix + "FileEdit");
  end.file->setToolTip(toolTip);
  end.browse = new QPushButton(QObject::tr("Browse..."));
  end.browse->setObjectName(prefix + "BrowseButton");
  auto* fileRow = new QHBoxLayout;
  fileRow->addWidget(end.file, 1);
  fileRow->addWidget(end.browse);
  outForm->addRow(QObject::tr("File"), fileRow);
  outer->addWidget(outBox);

  end.status = new QLabel;
  end.status->setObjectName(prefix + "DialogStatus");
  end.status->setWordWrap(true);
  outer->addWidget(end.status);
  end.buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  end.buttons->setObjectName(prefix + "DialogButtons");
  end.buttons->button(QDialogButtonBox::Ok)->setText(QObject::tr("Export"));
  outer->addWidget(end.buttons);
  QObject::connect(end.buttons, &QDialogButtonBox::accepted, dialog, &QDialog::accept);
  QObject::connect(end.buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);
  return end;
}

/// Fills a label choice for mask item `mask`: a label map's labels after "All labels" (data = the
/// label value, 0 = all), `selected` chosen; for any other item one disabled "nonzero voxels".
inline void fillLabelCombo(QComboBox* combo, const Study& study, ItemId mask, int selected) {
  combo->clear();
  auto lm = study.itemAs<LabelMapItem>(mask);
  if (!lm) {
    combo->addItem(QObject::tr("nonzero voxels"), 0);
    combo->setEnabled(false);
    return;
  }
  combo->setEnabled(true);
  combo->addItem(QObject::tr("All labels"), 0);
  for (const Label& l : lm->labels())
    combo->addItem(QString("%1  %2").arg(l.value).arg(QString::fromStdString(l.name)), l.value);
  combo->setCurrentIndex(std::max(0, combo->findData(selected)));
}

}  // namespace viren
