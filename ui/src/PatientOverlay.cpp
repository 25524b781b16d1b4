#include "viren/ui/PatientOverlay.h"

#include <QFontMetrics>
#include <QPainter>
#include <algorithm>

#include "viren/core/Volume.h"

namespace viren {

// DICOM DA values are YYYYMMDD; shown as ISO YYYY-MM-DD. Anything else (a partial or
// already formatted date) is shown as it is rather than guessed at.
QString formatDicomDate(const std::string& d) {
  const QString s = QString::fromStdString(d).trimmed();
  if (s.size() == 8 && std::all_of(s.begin(), s.end(), [](QChar c) { return c.isDigit(); }))
    return s.left(4) + "-" + s.mid(4, 2) + "-" + s.mid(6, 2);
  return s;
}

// DICOM PN value to "Family, Given Middle".
QString formatPersonName(const std::string& name) {
  // Components family^given^middle^prefix^suffix; empty trailing ones are dropped.
  QStringList parts = QString::fromStdString(name).trimmed().split('^');
  for (QString& p : parts) p = p.trimmed();
  while (!parts.isEmpty() && parts.back().isEmpty()) parts.removeLast();
  if (parts.size() <= 1) return parts.value(0);
  const QString family = parts.takeFirst();
  // Empty inner components (e.g. "Doe^^Jr") leave no double spaces.
  parts.removeAll(QString());
  return family + ", " + parts.join(' ');
}

namespace {
// DICOM pads values with spaces to an even length; trimmed so a padded empty value counts as
// empty.
QString str(const std::string& s) { return QString::fromStdString(s).trimmed(); }
}  // namespace

// The text in the view corners, as on a PACS viewer: who (top left) and what study and
// series (top right). Anonymizing removes exactly the identifying fields: name, ID, birth
// date, sex and institution.
CornerText patientCornerText(const VolumeMetadata& m, bool anonymized) {
  CornerText t;
  if (anonymized) {
    t.topLeft << QObject::tr("Anonymized");
  } else {
    if (!str(m.patientName).isEmpty()) t.topLeft << formatPersonName(m.patientName);
    if (!str(m.patientId).isEmpty()) t.topLeft << QObject::tr("ID %1").arg(str(m.patientId));
    QStringList birth;
    if (!str(m.patientBirthDate).isEmpty())
      birth << QObject::tr("born %1").arg(formatDicomDate(m.patientBirthDate));
    if (!str(m.patientSex).isEmpty()) birth << str(m.patientSex);
    if (!birth.isEmpty()) t.topLeft << birth.join("  ");
    if (!str(m.institutionName).isEmpty()) t.topRight << str(m.institutionName);
  }
  // Study date and descriptions do not identify the patient on their own; the series is needed
  // to know which images one looks at, anonymized or not.
  if (!str(m.studyDate).isEmpty()) t.topRight << formatDicomDate(m.studyDate);
  if (!str(m.studyDescription).isEmpty()) t.topRight << str(m.studyDescription);
  QStringList series;
  if (!str(m.seriesNumber).isEmpty()) series << QObject::tr("Se %1").arg(str(m.seriesNumber));
  if (!str(m.seriesDescription).isEmpty()) series << str(m.seriesDescription);
  if (!str(m.modality).isEmpty()) series << str(m.modality);
  if (!series.isEmpty()) t.topRight << series.join("  ");
  return t;
}

// The window title's part about the patient and the study, e.g. "Doe, John (ID 123) -
// Colonography 2024-01-31"; empty when the volume has no such metadata (raw files).
QString patientTitle(const VolumeMetadata& m, bool anonymized) {
  QString who;
  if (anonymized) {
    who = QObject::tr("Anonymized");
  } else if (!str(m.patientName).isEmpty() || !str(m.patientId).isEmpty()) {
    who = formatPersonName(m.patientName);
    if (!str(m.patientId).isEmpty())
      who +=
          (who.isEmpty() ? QString() : QString(" ")) + QObject::tr("(ID %1)").arg(str(m.patientId));
  }
  QString study = str(m.studyDescription);
  if (study.isEmpty()) study = str(m.seriesDescription);
  if (!str(m.studyDate).isEmpty())
    study += (study.isEmpty() ? QString() : QString(" ")) + formatDicomDate(m.studyDate);
  if (who.isEmpty()) return study;
  return study.isEmpty() ? who : who + " - " + study;
}

void drawCornerText(QPainter& p, const QSize& size, const CornerText& t) {
  p.save();
  QFont font = p.font();
  font.setPixelSize(12);
  font.setBold(false);
  p.setFont(font);
  const QFontMetrics fm(font);
  // Below the top orientation label's row only where that label is (the middle): the corners
  // start at the top.
  auto draw = [&](const QStringList& lines, bool right) {
    double y = 4 + fm.ascent();
    for (const QString& line : lines) {
      // Each corner gets at most half the width, so left and right texts never overlap.
      const QString text = fm.elidedText(line, Qt::ElideRight, size.width() / 2 - 30);
      const double x = right ? size.width() - 6 - fm.horizontalAdvance(text) : 6;
      p.setPen(QColor(0, 0, 0, 160));  // shadow: readable on bright bone and on black air
      p.drawText(QPointF(x + 1, y + 1), text);
      p.setPen(QColor(220, 220, 220));
      p.drawText(QPointF(x, y), text);
      y += fm.height();
    }
  };
  draw(t.topLeft, false);
  draw(t.topRight, true);
  p.restore();
}

}  // namespace viren
