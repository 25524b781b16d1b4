#pragma once
/// \file FormWidgets.h
/// Small builders for the module panes' option forms.

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QString>
#include <algorithm>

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
