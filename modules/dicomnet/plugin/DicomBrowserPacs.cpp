// The DICOM Browser pane's PACS side (DicomBrowserPane.h): the query of the filters at a node,
// the series query of an expanded study, and the retrieve of a study or series into the local
// database.
#include <QComboBox>
#include <QDir>
#include <QFileInfo>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QTreeView>
#include <QUuid>
#include <filesystem>
#include <memory>

#include "DicomBrowserPane.h"
#include "DicomBrowserUi.h"
#include "viren/core/Error.h"

namespace viren {

using namespace dicomnet;

namespace {

/// The chosen node of the source combo (a copy: the store may change meanwhile), or nullopt.
std::optional<NodeConfig> nodeOf(DicomBrowserUi& owner, const QString& name) {
  if (const NodeConfig* n = owner.nodes().find(name)) return *n;
  return std::nullopt;
}

}  // namespace

void DicomBrowserPane::query() {
  const QString name = source_->currentData().toString();
  const std::optional<NodeConfig> node = nodeOf(owner_, name);
  if (!node) return;
  const LocalAe local = owner_.nodes().get().local;
  const std::vector<FindQuery> queries = toFindQueries(filter());
  auto answers = std::make_shared<std::vector<std::vector<FindMatch>>>();
  setStatus(tr("Querying %1...").arg(name));
  owner_.startJob(
      tr("Querying %1").arg(name),
      [node, local, queries, answers](Progress& p) {
        for (std::size_t i = 0; i < queries.size(); ++i) {
          const Progress::Range r =
              p.range(double(i) / queries.size(), double(i + 1) / queries.size());
          answers->push_back(dicomnet::find(node->node, local, queries[i], {}, &r));
        }
      },
      [this, name, answers](bool ok, bool canceled, const QString& error) {
        if (!ok) {
          setStatus(canceled ? error.isEmpty() ? tr("Query canceled.") : error
                             : tr("Query failed: %1").arg(error));
          if (!canceled) owner_.showError(tr("Query %1").arg(name), error);
          return;
        }
        const std::vector<FindMatch> studies = mergeMatches(*answers);
        fillFromFind(model_, studies);
        tree_->expandToDepth(0);
        fitColumns();
        setStatus(tr("%1 at %2")
                      .arg(countOf(static_cast<int>(studies.size()), "study", "studies"), name));
        updateButtons();
      });
}

// Expanding a study of a query asks the node for its series (once).
void DicomBrowserPane::onExpanded(const QModelIndex& index) {
  if (isLocal()) return;
  QStandardItem* study = model_.itemFromIndex(index.siblingAtColumn(kColName));
  if (!study || study->data(kRoleLevel).toInt() != static_cast<int>(BrowserLevel::Study) ||
      study->data(kRoleSeriesQueried).toBool())
    return;
  const std::optional<NodeConfig> node = nodeOf(owner_, source_->currentData().toString());
  if (!node) return;
  const LocalAe local = owner_.nodes().get().local;
  FindQuery q;
  q.level = QueryLevel::Series;
  q.studyInstanceUid = study->data(kRoleStudyUid).toString().toStdString();
  study->setData(true, kRoleSeriesQueried);  // not asked twice while the answer is on its way
  const QString studyUid = study->data(kRoleStudyUid).toString();
  auto answer = std::make_shared<std::vector<FindMatch>>();
  owner_.startJob(
      tr("Querying the series of a study"),
      [node, local, q, answer](Progress& p) {
        const Progress::Range r = p.range();
        *answer = dicomnet::find(node->node, local, q, {}, &r);
      },
      [this, studyUid, answer](bool ok, bool canceled, const QString& error) {
        // The tree may have been filled anew meanwhile: the study is looked up again.
        QStandardItem* s = findStudyItem(model_, studyUid);
        if (!s) return;
        if (!ok) {
          s->setData(false, kRoleSeriesQueried);  // expanding again asks again
          if (s->rowCount() > 0)
            s->child(0)->setText(
                tr("(series query failed: collapse and "
                   "expand to try again)"));
          if (!canceled) owner_.showError(tr("Series query"), error);
          return;
        }
        addSeriesMatches(s, *answer);
        QTimer::singleShot(0, this, &DicomBrowserPane::fitColumns);
        applyThumbnails();  // series already retrieved show their picture
        renderMissingThumbnails();
        updateButtons();
      });
}

void DicomBrowserPane::retrieveSelected() {
  QStandardItem* item = selectedItem();
  if (isLocal() || !item) return;
  const auto level = static_cast<BrowserLevel>(item->data(kRoleLevel).toInt());
  const QString studyUid = item->data(kRoleStudyUid).toString();
  const QString seriesUid =
      level == BrowserLevel::Series ? item->data(kRoleSeriesUid).toString() : QString();
  if (level == BrowserLevel::Patient || (level == BrowserLevel::Series && seriesUid.isEmpty()))
    return;
  const QString name = source_->currentData().toString();
  const std::optional<NodeConfig> node = nodeOf(owner_, name);
  if (!node) return;
  const LocalAe local = owner_.nodes().get().local;
  const std::string dbFile = owner_.databaseFile();
  auto retrieved = std::make_shared<RetrieveResult>();
  auto imported = std::make_shared<ImportResult>();
  openRetrieved_->hide();
  setStatus(tr("Retrieving from %1...").arg(name));
  owner_.startJob(
      node->useMove ? tr("Retrieving from %1 (C-MOVE)").arg(name)
                    : tr("Retrieving from %1 (C-GET)").arg(name),
      [node, local, dbFile, studyUid, seriesUid, retrieved, imported](Progress& p) {
        StudyDb db(dbFile);  // the worker's own connection
        // Into a folder of the database's storage area (same file system: the import's copies
        // are cheap), removed afterwards whatever happens.
        const std::filesystem::path incoming =
            std::filesystem::path(db.storageDir()) /
            (".incoming-" + QUuid::createUuid().toString(QUuid::WithoutBraces).toStdString());
        struct Cleanup {
          std::filesystem::path dir;
          ~Cleanup() {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
          }
        } cleanup{incoming};
        const Progress::Range net = p.range(0.0, 0.8);
        *retrieved = node->useMove ? dicomnet::move(node->node, local, studyUid.toStdString(),
                                                    seriesUid.toStdString(), incoming.string(), net)
                                   : dicomnet::get(node->node, local, studyUid.toStdString(),
                                                   seriesUid.toStdString(), incoming.string(), net);
        p.setMessage("Importing into the study database");
        *imported = db.import({incoming.string()}, ImportMode::Copy, p.range(0.8, 1.0));
      },
      [this, name, studyUid, seriesUid, retrieved, imported](bool ok, bool canceled,
                                                             const QString& error) {
        if (!ok) {
          setStatus(canceled ? error.isEmpty() ? tr("Retrieve canceled.") : error
                             : tr("Retrieve failed: %1").arg(error));
          if (!canceled) owner_.showError(tr("Retrieve from %1").arg(name), error);
          emit owner_.databaseChanged({});  // canceled while importing: what was committed stays
          return;
        }
        QString text = tr("Retrieved %1 from %2")
                           .arg(countOf(retrieved->completed, "instance", "instances"), name);
        if (retrieved->failed) text += tr(", %1 failed at the node").arg(retrieved->failed);
        text += QStringLiteral("; ") + DicomBrowserUi::importSummary(*imported) + '.';
        setStatus(text);
        emit owner_.databaseChanged({studyUid});
        renderMissingThumbnails();  // the retrieved series' pictures in the node's tree
        if (imported->added + imported->duplicates > 0) {
          retrievedStudy_ = studyUid;
          retrievedSeries_ = seriesUid;
          openRetrieved_->show();
        }
      });
}

}  // namespace viren
