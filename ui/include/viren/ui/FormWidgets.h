#pragma once
/// \file FormWidgets.h
/// Small builders for the module panes' option forms.

#include <QDoubleSpinBox>
#include <QString>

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

}  // namespace viren
