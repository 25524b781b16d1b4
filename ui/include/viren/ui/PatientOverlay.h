#pragma once
/// \file PatientOverlay.h
/// The patient and study identity every image view shows in its top corners (as PACS viewers do):
/// top left the patient (name, ID, birth date and sex), top right the study (institution, study
/// date, description, series). From the volume's metadata (DICOM tags where the file had them;
/// absent lines are left out). Anonymized display (View > Anonymize Display) hides every line
/// that identifies the patient or the institution and shows "Anonymized" instead, in the views
/// and in the window title; the data themselves are unchanged.

#include <QSize>
#include <QString>
#include <QStringList>

class QPainter;

namespace viren {

struct VolumeMetadata;

struct CornerText {
  QStringList topLeft;   ///< patient lines
  QStringList topRight;  ///< study lines
};

/// "20240131" -> "2024-01-31"; anything else is returned as it is.
QString formatDicomDate(const std::string& yyyymmdd);
/// DICOM person name "DOE^JANE^^^" -> "DOE, JANE"; other text unchanged.
QString formatPersonName(const std::string& name);

CornerText patientCornerText(const VolumeMetadata& metadata, bool anonymized);
/// "DOE, JANE (ID 12345) - CT COLON" for the window title; "Anonymized - CT COLON" when
/// anonymized; only the study description when the patient is unknown; empty when nothing is.
QString patientTitle(const VolumeMetadata& metadata, bool anonymized);
/// Draws the two corners' lines (12 px, light grey on a faint shadow for any background).
void drawCornerText(QPainter& painter, const QSize& size, const CornerText& text);

}  // namespace viren
