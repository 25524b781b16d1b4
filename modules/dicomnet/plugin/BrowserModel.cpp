#include "BrowserModel.h"

#include <QFile>
#include <QFileInfo>
#include <QMap>
#include <algorithm>
#include <tuple>

namespace viren::dicomnet {

namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

QString value(const FindMatch& m, const char* key) {
  const auto it = m.find(key);
  return it == m.end() ? QString() : q(it->second);
}

QString dicomDate(const QDate& d) { return d.isValid() ? d.toString("yyyyMMdd") : QString(); }

/// A read-only row of kColumnCount cells; the first carries the level and UIDs.
QList<QStandardItem*> makeRow(BrowserLevel level, const QString& studyUid,
                              const QString& seriesUid) {
  QList<QStandardItem*> row;
  for (int c = 0; c < kColumnCount; ++c) {
    auto* item = new QStandardItem;
    item->setEditable(false);
    row << item;
  }
  row[kColName]->setData(static_cast<int>(level), kRoleLevel);
  row[kColName]->setData(studyUid, kRoleStudyUid);
  row[kColName]->setData(seriesUid, kRoleSeriesUid);
  row[kColInstances]->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return row;
}

void setHeaders(QStandardItemModel& model) {
  model.clear();
  model.setColumnCount(kColumnCount);
  model.setHorizontalHeaderLabels(
      {QStringLiteral("Patient / Study / Series"), QStringLiteral("Patient ID"),
       QStringLiteral("Birth date"), QStringLiteral("Sex"), QStringLiteral("Study date"),
       QStringLiteral("Accession"), QStringLiteral("Modality"), QStringLiteral("Instances")});
}

/// The patient row of (id, name) under the root, created at the end when new.
QStandardItem* patientRow(QStandardItemModel& model, QMap<QString, QStandardItem*>& patients,
                          const QString& id, const std::string& name, const QString& birth,
                          const QString& sex) {
  const QString key = id + '\n' + q(name);
  if (QStandardItem* p = patients.value(key)) return p;
  QList<QStandardItem*> row = makeRow(BrowserLevel::Patient, {}, {});
  row[kColName]->setText(displayName(name));
  row[kColPatientId]->setText(id);
  row[kColBirthDate]->setText(displayDate(birth.toStdString()));
  row[kColSex]->setText(sex);
  model.appendRow(row);
  patients.insert(key, row[kColName]);
  return row[kColName];
}

QList<QStandardItem*> studyRow(const QString& uid, const QString& description, const QString& date,
                               const QString& accession, const QString& modalities, int instances) {
  QList<QStandardItem*> row = makeRow(BrowserLevel::Study, uid, {});
  row[kColName]->setText(description.isEmpty() ? QStringLiteral("(no description)") : description);
  row[kColName]->setToolTip(QStringLiteral("Study Instance UID %1").arg(uid));
  row[kColDate]->setText(displayDate(date.toStdString()));
  row[kColAccession]->setText(accession);
  row[kColModality]->setText(QString(modalities).replace('\\', QStringLiteral(", ")));
  if (instances > 0) row[kColInstances]->setText(QString::number(instances));
  row[kColName]->setData(instances, kRoleInstances);
  return row;
}

QList<QStandardItem*> seriesRow(const QString& studyUid, const QString& uid, const QString& number,
                                const QString& description, const QString& modality,
                                int instances) {
  QList<QStandardItem*> row = makeRow(BrowserLevel::Series, studyUid, uid);
  QString text = description.isEmpty() ? QStringLiteral("(no description)") : description;
  if (!number.isEmpty()) text = QStringLiteral("#%1  %2").arg(number, text);
  row[kColName]->setText(text);
  row[kColName]->setToolTip(QStringLiteral("Series Instance UID %1").arg(uid));
  row[kColModality]->setText(modality);
  if (instances > 0) row[kColInstances]->setText(QString::number(instances));
  row[kColName]->setData(instances, kRoleInstances);
  return row;
}

}  // namespace

QString displayName(const std::string& dicomName) {
  QStringList parts = q(dicomName).split('^');
  while (!parts.isEmpty() && parts.back().trimmed().isEmpty()) parts.pop_back();
  for (QString& p : parts) p = p.trimmed();
  if (parts.isEmpty()) return QStringLiteral("(no name)");
  QString out = parts.front();
  if (parts.size() > 1) out += QStringLiteral(", ") + parts.mid(1).join(' ').simplified();
  return out;
}

QString countOf(int n, const QString& singular, const QString& plural) {
  return QStringLiteral("%1 %2").arg(n).arg(n == 1 ? singular : plural);
}

QString displayDate(const std::string& yyyymmdd) {
  const QDate d = QDate::fromString(q(yyyymmdd), "yyyyMMdd");
  return d.isValid() ? d.toString(Qt::ISODate) : q(yyyymmdd);
}

QStringList datePresetNames() {
  return {QStringLiteral("Any date"),     QStringLiteral("Today"),
          QStringLiteral("Yesterday"),    QStringLiteral("Last 7 days"),
          QStringLiteral("Last 30 days"), QStringLiteral("Last year"),
          QStringLiteral("Custom range")};
}

std::pair<QDate, QDate> datePresetRange(DatePreset preset, const QDate& today) {
  switch (preset) {
    case DatePreset::Today:
      return {today, today};
    case DatePreset::Yesterday:
      return {today.addDays(-1), today.addDays(-1)};
    case DatePreset::Last7Days:
      return {today.addDays(-6), today};
    case DatePreset::Last30Days:
      return {today.addDays(-29), today};
    case DatePreset::LastYear:
      return {today.addYears(-1).addDays(1), today};
    case DatePreset::Any:
    case DatePreset::Custom:
      break;
  }
  return {};
}

StudyFilter toStudyFilter(const BrowserFilter& f) {
  StudyFilter s;
  s.text = f.text.trimmed().toStdString();
  s.dateFrom = dicomDate(f.from).toStdString();
  s.dateTo = dicomDate(f.to).toStdString();
  s.modality = f.modality.trimmed().toUpper().toStdString();
  return s;
}

std::vector<FindQuery> toFindQueries(const BrowserFilter& f) {
  FindQuery base;
  base.level = QueryLevel::Study;
  base.studyDateFrom = dicomDate(f.from).toStdString();
  base.studyDateTo = dicomDate(f.to).toStdString();
  base.modality = f.modality.trimmed().toUpper().toStdString();
  const QString text = f.text.trimmed();
  if (text.isEmpty()) return {base};
  const bool wild = text.contains('*') || text.contains('?');
  const std::string pattern = (wild ? text : QStringLiteral("*%1*").arg(text)).toStdString();
  FindQuery byName = base, byId = base, byAccession = base;
  byName.patientName = pattern;
  byId.patientId = wild ? pattern : text.toStdString();
  byAccession.accessionNumber = wild ? pattern : text.toStdString();
  return {byName, byId, byAccession};
}

std::vector<FindMatch> mergeMatches(const std::vector<std::vector<FindMatch>>& answers) {
  std::vector<FindMatch> out;
  QStringList seen;
  for (const auto& answer : answers)
    for (const FindMatch& m : answer) {
      const QString uid = value(m, "StudyInstanceUID");
      if (uid.isEmpty() || seen.contains(uid)) continue;
      seen << uid;
      out.push_back(m);
    }
  return out;
}

void fillFromDatabase(QStandardItemModel& model, const std::vector<StudyRecord>& studies) {
  setHeaders(model);
  QMap<QString, QStandardItem*> patients;
  for (const StudyRecord& s : studies) {
    QStandardItem* patient = patientRow(model, patients, q(s.patientId), s.patientName,
                                        q(s.patientBirthDate), q(s.patientSex));
    QList<QStandardItem*> row =
        studyRow(q(s.studyInstanceUid), q(s.studyDescription), q(s.studyDate), q(s.accessionNumber),
                 q(s.modalities), s.instanceCount);
    for (const SeriesRecord& r : s.series)
      row[kColName]->appendRow(seriesRow(q(s.studyInstanceUid), q(r.seriesInstanceUid),
                                         q(r.seriesNumber), q(r.description), q(r.modality),
                                         r.instanceCount));
    patient->appendRow(row);
  }
}

void fillFromFind(QStandardItemModel& model, const std::vector<FindMatch>& answer) {
  setHeaders(model);
  // As the database lists them, whatever order the node answered in: newest study first (then
  // by study time and UID, so that the tree is the same on every query).
  std::vector<FindMatch> studies = answer;
  std::stable_sort(studies.begin(), studies.end(), [](const FindMatch& a, const FindMatch& b) {
    const auto key = [](const FindMatch& m) {
      return std::make_tuple(value(m, "StudyDate"), value(m, "StudyTime"));
    };
    if (key(a) != key(b)) return key(a) > key(b);
    return value(a, "StudyInstanceUID") < value(b, "StudyInstanceUID");
  });
  QMap<QString, QStandardItem*> patients;
  for (const FindMatch& m : studies) {
    QStandardItem* patient =
        patientRow(model, patients, value(m, "PatientID"), value(m, "PatientName").toStdString(),
                   value(m, "PatientBirthDate"), value(m, "PatientSex"));
    QList<QStandardItem*> row =
        studyRow(value(m, "StudyInstanceUID"), value(m, "StudyDescription"), value(m, "StudyDate"),
                 value(m, "AccessionNumber"), value(m, "ModalitiesInStudy"),
                 value(m, "NumberOfStudyRelatedInstances").toInt());
    // A placeholder child makes the study expandable; expanding it queries its series.
    QList<QStandardItem*> pending = makeRow(BrowserLevel::Series, value(m, "StudyInstanceUID"), {});
    pending[kColName]->setText(QStringLiteral("(expand to query the series)"));
    pending[kColName]->setEnabled(false);
    row[kColName]->appendRow(pending);
    row[kColName]->setData(false, kRoleSeriesQueried);
    patient->appendRow(row);
  }
}

void addSeriesMatches(QStandardItem* study, const std::vector<FindMatch>& series) {
  study->removeRows(0, study->rowCount());
  std::vector<FindMatch> sorted = series;
  std::stable_sort(sorted.begin(), sorted.end(), [](const FindMatch& a, const FindMatch& b) {
    return value(a, "SeriesNumber").toInt() < value(b, "SeriesNumber").toInt();
  });
  const QString studyUid = study->data(kRoleStudyUid).toString();
  int total = 0;
  for (const FindMatch& m : sorted) {
    const int n = value(m, "NumberOfSeriesRelatedInstances").toInt();
    total += n;
    study->appendRow(seriesRow(studyUid, value(m, "SeriesInstanceUID"), value(m, "SeriesNumber"),
                               value(m, "SeriesDescription"), value(m, "Modality"), n));
  }
  study->setData(true, kRoleSeriesQueried);
  // A node that did not count the study's instances: the sum of its series.
  if (study->data(kRoleInstances).toInt() <= 0 && total > 0) {
    study->setData(total, kRoleInstances);
    if (QStandardItem* parent = study->parent())
      parent->child(study->row(), kColInstances)->setText(QString::number(total));
  }
}

QStandardItem* findStudyItem(const QStandardItemModel& model, const QString& studyUid) {
  for (int p = 0; p < model.rowCount(); ++p) {
    QStandardItem* patient = model.item(p, kColName);
    for (int s = 0; s < patient->rowCount(); ++s)
      if (patient->child(s)->data(kRoleStudyUid).toString() == studyUid) return patient->child(s);
  }
  return nullptr;
}

QStandardItem* largestSeries(const QStandardItem* study) {
  QStandardItem* best = nullptr;
  for (int r = 0; r < study->rowCount(); ++r) {
    QStandardItem* s = study->child(r);
    if (s->data(kRoleSeriesUid).toString().isEmpty()) continue;
    if (!best || s->data(kRoleInstances).toInt() > best->data(kRoleInstances).toInt()) best = s;
  }
  return best;
}

bool isDicomPart10File(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return false;
  const QByteArray head = f.read(132);
  return head.size() == 132 && head.mid(128, 4) == "DICM";
}

bool dropIsForImport(const QStringList& paths) {
  if (paths.isEmpty()) return false;
  for (const QString& p : paths)
    if (QFileInfo(p).isDir()) return true;
  if (paths.size() < 2) return false;
  return std::all_of(paths.begin(), paths.end(), isDicomPart10File);
}

}  // namespace viren::dicomnet
