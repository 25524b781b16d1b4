#pragma once
/// \file BrowserModel.h
/// What the DICOM browser pane shows, without widgets (headless tests): the patient / study /
/// series tree of the local database or of a PACS query, the search and date filters turned
/// into a StudyFilter (local) or C-FIND queries (PACS), the date presets, and which drops the
/// pane's import takes. QtCore/QtGui and the dicomnet logic only.

#include <QDate>
#include <QStandardItemModel>
#include <QString>
#include <QStringList>
#include <optional>
#include <vector>

#include "viren/dicomnet/Dimse.h"
#include "viren/dicomnet/StudyDb.h"

namespace viren::dicomnet {

/// The tree's columns (one header for the three levels).
enum BrowserColumn {
  kColName,       ///< patient name / study description / "#N series description"
  kColPatientId,  ///< patient: ID
  kColBirthDate,  ///< patient: birth date
  kColSex,        ///< patient: sex
  kColDate,       ///< study: date
  kColAccession,  ///< study: accession number
  kColModality,   ///< study: modalities; series: modality
  kColInstances,  ///< study and series: instance count
  kColumnCount
};

/// The item data roles of column kColName.
enum BrowserRole {
  kRoleLevel = Qt::UserRole + 1,  ///< BrowserLevel
  kRoleStudyUid,
  kRoleSeriesUid,
  kRoleInstances,      ///< int: instances (study, series)
  kRoleSeriesQueried,  ///< bool: a PACS study whose series were queried
};

enum class BrowserLevel { Patient = 1, Study = 2, Series = 3 };

/// "DOE^JANE^^^" -> "DOE, JANE"; empty -> "(no name)".
QString displayName(const std::string& dicomName);
/// "1 study", "3 studies": `n` with the singular or the plural noun.
QString countOf(int n, const QString& singular, const QString& plural);
/// "20240315" -> "2024-03-15"; anything else as given.
QString displayDate(const std::string& yyyymmdd);

/// The pane's filters.
struct BrowserFilter {
  QString text;      ///< patient name / ID / description / accession; '*' '?' wildcards
  QDate from, to;    ///< null: open
  QString modality;  ///< empty: any
};

/// Quick presets of the date filter, relative to `today`.
enum class DatePreset { Any, Today, Yesterday, Last7Days, Last30Days, LastYear, Custom };
QStringList datePresetNames();
/// The range of a preset (Custom and Any: both null).
std::pair<QDate, QDate> datePresetRange(DatePreset preset, const QDate& today);

/// The local database's filter (dates as YYYYMMDD).
StudyFilter toStudyFilter(const BrowserFilter& filter);
/// The study-level C-FIND queries for a filter: one by patient name (the text with '*' around
/// it when it has no wildcard), and with a text also one by patient ID and one by accession
/// number (a node matches each attribute on its own; the pane merges the answers by Study
/// Instance UID). Without a text: one query for every study of the dates and modality.
std::vector<FindQuery> toFindQueries(const BrowserFilter& filter);
/// The study-level matches of several queries, each Study Instance UID once (first kept).
std::vector<FindMatch> mergeMatches(const std::vector<std::vector<FindMatch>>& answers);

/// Fills `model` (cleared, headers set) with the database's studies, grouped under their
/// patients (by patient ID and name), in the order given.
void fillFromDatabase(QStandardItemModel& model, const std::vector<StudyRecord>& studies);
/// Fills `model` with the study-level matches of a PACS query, newest study first (each study's
/// series come later, addSeriesMatches, when it is expanded).
void fillFromFind(QStandardItemModel& model, const std::vector<FindMatch>& studies);
/// Puts the series-level matches under `study` (its old children replaced), by series number.
void addSeriesMatches(QStandardItem* study, const std::vector<FindMatch>& series);

/// The study row of `studyUid` in `model`, or null.
QStandardItem* findStudyItem(const QStandardItemModel& model, const QString& studyUid);
/// The series of a study row that has the most instances (ties: the first), or null.
QStandardItem* largestSeries(const QStandardItem* study);

/// The drop rule of the browser's import: a drop that holds a folder (imported whole, any
/// DICOM in it), or two or more files that are all DICOM Part 10 files (the "DICM" marker).
/// A single file (a DICOM slice, a .nrrd or .nii volume, a session) is not taken: it opens as a
/// study, as it always did.
bool dropIsForImport(const QStringList& paths);
/// True when `path` is a file with the DICOM Part 10 preamble and "DICM" marker.
bool isDicomPart10File(const QString& path);

}  // namespace viren::dicomnet
