#include "DicomBrowserPane.h"

#include <QComboBox>
#include <QDateEdit>
#include <QDir>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QTimer>
#include <QToolButton>
#include <QTreeView>
#include <QUuid>
#include <QVBoxLayout>
#include <algorithm>
#include <filesystem>

#include "DicomBrowserUi.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

using namespace dicomnet;

namespace {

constexpr int kThumbSize = 96;   // rendered
constexpr int kIconSize = 48;    // shown in the tree
constexpr int kLocalSource = 0;  // the source combo's first entry

/// An empty frame where a series has no thumbnail (yet), so that rows line up.
QIcon placeholderIcon() {
  QPixmap p(kIconSize, kIconSize);
  p.fill(Qt::transparent);
  QPainter painter(&p);
  painter.setPen(QColor(128, 128, 128, 140));
  painter.drawRect(0, 0, kIconSize - 1, kIconSize - 1);
  return QIcon(p);
}

QIcon thumbnailIcon(const QImage& image) {
  QPixmap p(kIconSize, kIconSize);
  p.fill(Qt::black);
  QPainter painter(&p);
  const QImage s =
      image.scaled(kIconSize, kIconSize, Qt::KeepAspectRatio, Qt::SmoothTransformation);
  painter.drawImage((kIconSize - s.width()) / 2, (kIconSize - s.height()) / 2, s);
  return QIcon(p);
}

BrowserLevel levelOf(const QStandardItem* item) {
  return static_cast<BrowserLevel>(item->data(kRoleLevel).toInt());
}

}  // namespace

DicomBrowserPane::DicomBrowserPane(DicomBrowserUi& owner, QWidget* parent)
    : QWidget(parent), owner_(owner) {
  setObjectName("DicomBrowserPane");
  buildUi();
  connect(&owner_, &DicomBrowserUi::nodesChanged, this, &DicomBrowserPane::reloadSources);
  connect(&owner_, &DicomBrowserUi::databaseChanged, this, [this](const QStringList& select) {
    pendingSelect_ = select;
    localDirty_ = true;
    if (isLocal() && isVisible()) refreshLocal();
  });
  // The nodes come from the settings, which the launcher allows only after the plugins
  // registered: read once the event loop runs.
  QTimer::singleShot(0, this, &DicomBrowserPane::reloadSources);
}

DicomBrowserPane::~DicomBrowserPane() {
  if (thumbJob_) {  // its work refers to the cache, which outlives it; stop it all the same
    thumbJob_->cancel();
    thumbJob_->wait();
  }
}

void DicomBrowserPane::buildUi() {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(4, 4, 4, 4);
  outer->setSpacing(4);

  auto* top = new QHBoxLayout;
  top->addWidget(new QLabel(tr("Source:")));
  source_ = new QComboBox;
  source_->setObjectName("dicomSource");
  source_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  source_->addItem(tr("Local database"));
  top->addWidget(source_, 1);
  queryButton_ = new QPushButton(tr("Refresh"));
  queryButton_->setObjectName("dicomQuery");
  top->addWidget(queryButton_);
  auto* nodesButton = new QPushButton(tr("Nodes..."));
  nodesButton->setObjectName("dicomNodes");
  nodesButton->setToolTip(tr("Configure the PACS nodes (Tools > PACS Nodes...)"));
  top->addWidget(nodesButton);
  outer->addLayout(top);

  auto* filters = new QHBoxLayout;
  search_ = new QLineEdit;
  search_->setObjectName("dicomSearch");
  search_->setClearButtonEnabled(true);
  search_->setPlaceholderText(tr("Patient name, ID, description, accession (* ?)"));
  filters->addWidget(search_, 3);
  datePreset_ = new QComboBox;
  datePreset_->setObjectName("dicomDatePreset");
  datePreset_->addItems(datePresetNames());
  filters->addWidget(datePreset_);
  modality_ = new QComboBox;
  modality_->setObjectName("dicomModality");
  modality_->setEditable(true);
  modality_->addItems(
      {tr("Any modality"), "CT", "MR", "PT", "NM", "US", "XA", "CR", "DX", "MG", "SR", "OT"});
  modality_->setToolTip(tr("Studies with a series of this modality"));
  filters->addWidget(modality_);
  outer->addLayout(filters);

  auto* dates = new QHBoxLayout;
  dates->addWidget(new QLabel(tr("Study date from")));
  from_ = new QDateEdit(QDate::currentDate().addDays(-7));
  from_->setObjectName("dicomDateFrom");
  from_->setCalendarPopup(true);
  from_->setDisplayFormat("yyyy-MM-dd");
  dates->addWidget(from_);
  dates->addWidget(new QLabel(tr("to")));
  to_ = new QDateEdit(QDate::currentDate());
  to_->setObjectName("dicomDateTo");
  to_->setCalendarPopup(true);
  to_->setDisplayFormat("yyyy-MM-dd");
  dates->addWidget(to_);
  dates->addStretch(1);
  outer->addLayout(dates);
  from_->setEnabled(false);
  to_->setEnabled(false);

  tree_ = new QTreeView;
  tree_->setObjectName("dicomTree");
  tree_->setModel(&model_);
  tree_->setIconSize(QSize(kIconSize, kIconSize));
  tree_->setUniformRowHeights(false);
  tree_->setAlternatingRowColors(true);
  tree_->setSelectionMode(QAbstractItemView::SingleSelection);
  tree_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  tree_->setExpandsOnDoubleClick(false);
  tree_->header()->setStretchLastSection(false);
  tree_->setMinimumSize(200, 120);
  outer->addWidget(tree_, 1);

  auto* actions = new QHBoxLayout;
  importButton_ = new QToolButton;
  importButton_->setObjectName("dicomImport");
  importButton_->setText(tr("Import"));
  importButton_->setPopupMode(QToolButton::InstantPopup);
  auto* importMenu = new QMenu(importButton_);
  importMenu->addAction(tr("Import Folder..."), this, [this] { importChosen(true); });
  importMenu->addAction(tr("Import Files..."), this, [this] { importChosen(false); });
  importButton_->setMenu(importMenu);
  actions->addWidget(importButton_);
  removeButton_ = new QPushButton(tr("Remove Study"));
  removeButton_->setObjectName("dicomRemove");
  actions->addWidget(removeButton_);
  retrieveButton_ = new QPushButton(tr("Retrieve"));
  retrieveButton_->setObjectName("dicomRetrieve");
  retrieveButton_->setToolTip(tr("Retrieve the selected study or series into the local database"));
  actions->addWidget(retrieveButton_);
  actions->addStretch(1);
  openButton_ = new QPushButton(tr("Open"));
  openButton_->setObjectName("dicomOpen");
  actions->addWidget(openButton_);
  outer->addLayout(actions);

  auto* statusRow = new QHBoxLayout;
  status_ = new QLabel;
  status_->setObjectName("dicomStatus");
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  statusRow->addWidget(status_, 1);
  openRetrieved_ = new QPushButton(tr("Open retrieved"));
  openRetrieved_->setObjectName("dicomOpenRetrieved");
  openRetrieved_->hide();
  statusRow->addWidget(openRetrieved_);
  outer->addLayout(statusRow);

  searchTimer_ = new QTimer(this);
  searchTimer_->setSingleShot(true);
  searchTimer_->setInterval(250);
  connect(searchTimer_, &QTimer::timeout, this, &DicomBrowserPane::filtersChanged);
  connect(search_, &QLineEdit::textChanged, this, [this] {
    if (isLocal()) searchTimer_->start();
  });
  connect(search_, &QLineEdit::returnPressed, this, [this] {
    searchTimer_->stop();
    isLocal() ? refreshLocal() : query();
  });
  connect(datePreset_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          &DicomBrowserPane::datePresetChanged);
  connect(from_, &QDateEdit::dateChanged, this, &DicomBrowserPane::filtersChanged);
  connect(to_, &QDateEdit::dateChanged, this, &DicomBrowserPane::filtersChanged);
  connect(modality_, &QComboBox::currentTextChanged, this, &DicomBrowserPane::filtersChanged);
  connect(source_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          &DicomBrowserPane::sourceChanged);
  connect(queryButton_, &QPushButton::clicked, this,
          [this] { isLocal() ? refreshLocal() : query(); });
  connect(nodesButton, &QPushButton::clicked, &owner_, &DicomBrowserUi::editNodes);
  connect(removeButton_, &QPushButton::clicked, this, &DicomBrowserPane::removeSelected);
  connect(retrieveButton_, &QPushButton::clicked, this, &DicomBrowserPane::retrieveSelected);
  connect(openButton_, &QPushButton::clicked, this, &DicomBrowserPane::openSelected);
  connect(openRetrieved_, &QPushButton::clicked, this,
          [this] { openLocalStudy(retrievedStudy_, retrievedSeries_); });
  connect(tree_, &QTreeView::expanded, this, &DicomBrowserPane::onExpanded);
  // Once the expanded rows are laid out.
  connect(tree_, &QTreeView::expanded, this,
          [this] { QTimer::singleShot(0, this, &DicomBrowserPane::fitColumns); });
  connect(tree_, &QTreeView::doubleClicked, this, &DicomBrowserPane::onDoubleClicked);
  connect(tree_->selectionModel(), &QItemSelectionModel::currentChanged, this,
          &DicomBrowserPane::updateButtons);
  sourceChanged();
}

// Each column as wide as its text (of the rows shown), the name column at least wide enough for
// a series' thumbnail, number and description two levels down.
void DicomBrowserPane::fitColumns() {
  for (int c = 0; c < kColumnCount; ++c) tree_->resizeColumnToContents(c);
  tree_->setColumnWidth(kColName, std::max(tree_->columnWidth(kColName), 240));
}

bool DicomBrowserPane::isLocal() const { return source_->currentIndex() <= kLocalSource; }

void DicomBrowserPane::reloadSources() {
  const QString current = source_->currentIndex() > kLocalSource ? source_->currentText() : "";
  const QSignalBlocker block(source_);
  while (source_->count() > 1) source_->removeItem(1);
  for (const NodeConfig& n : owner_.nodes().get().nodes)
    source_->addItem(QStringLiteral("PACS: %1").arg(QString::fromStdString(n.node.name)),
                     QString::fromStdString(n.node.name));
  const int again = current.isEmpty() ? -1 : source_->findText(current);
  source_->setCurrentIndex(again > 0 ? again : kLocalSource);
  if (again <= 0 && !current.isEmpty()) sourceChanged();
}

void DicomBrowserPane::sourceChanged() {
  const bool local = isLocal();
  queryButton_->setText(local ? tr("Refresh") : tr("Query"));
  queryButton_->setToolTip(local ? tr("List the local database's studies again")
                                 : tr("Query the node for the studies matching the filters"));
  importButton_->setVisible(local);
  removeButton_->setVisible(local);
  retrieveButton_->setVisible(!local);
  openButton_->setVisible(local);
  openRetrieved_->hide();
  model_.clear();
  if (local) {
    localDirty_ = true;
    if (isVisible()) refreshLocal();
  } else {
    setStatus(tr("Set the filters and press Query (Enter in the search field)."));
  }
  updateButtons();
}

BrowserFilter DicomBrowserPane::filter() const {
  BrowserFilter f;
  f.text = search_->text();
  if (datePreset_->currentIndex() != static_cast<int>(DatePreset::Any)) {
    f.from = from_->date();
    f.to = to_->date();
  }
  if (modality_->currentIndex() != 0 || modality_->currentText() != modality_->itemText(0))
    f.modality = modality_->currentText().trimmed();
  return f;
}

void DicomBrowserPane::datePresetChanged() {
  const auto preset = static_cast<DatePreset>(datePreset_->currentIndex());
  const bool custom = preset == DatePreset::Custom;
  from_->setEnabled(custom);
  to_->setEnabled(custom);
  if (!custom && preset != DatePreset::Any) {
    const auto [from, to] = datePresetRange(preset, QDate::currentDate());
    const QSignalBlocker b1(from_), b2(to_);
    from_->setDate(from);
    to_->setDate(to);
  }
  filtersChanged();
}

// The database is filtered as the user types; a node is asked only on Query (each C-FIND is a
// round trip to the PACS).
void DicomBrowserPane::filtersChanged() {
  if (isLocal() && isVisible()) refreshLocal();
}

void DicomBrowserPane::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  if (isLocal() && localDirty_) refreshLocal();
}

void DicomBrowserPane::setStatus(const QString& text) { status_->setText(text); }

void DicomBrowserPane::refreshLocal() {
  QString why;
  StudyDb* db = owner_.database(&why);
  if (!db) {
    model_.clear();
    setStatus(tr("The study database cannot be opened: %1").arg(why));
    return;
  }
  localDirty_ = false;
  std::vector<StudyRecord> studies;
  try {
    studies = db->studies(toStudyFilter(filter()));
  } catch (const std::exception& e) {
    setStatus(tr("The study database cannot be read: %1").arg(QString::fromUtf8(e.what())));
    return;
  }
  fillFromDatabase(model_, studies);
  tree_->expandToDepth(0);
  fitColumns();
  setStatus(tr("%1 in %2")
                .arg(countOf(static_cast<int>(studies.size()), "study", "studies"),
                     QDir::toNativeSeparators(QString::fromStdString(db->file()))));
  applyThumbnails();
  renderMissingThumbnails();
  for (const QString& uid : std::exchange(pendingSelect_, {}))
    if (selectStudy(uid)) break;
  updateButtons();
}

bool DicomBrowserPane::selectStudy(const QString& studyUid) {
  QStandardItem* study = findStudyItem(model_, studyUid);
  if (!study) return false;
  const QModelIndex index = model_.indexFromItem(study);
  tree_->expand(index.parent());
  tree_->expand(index);
  tree_->setCurrentIndex(index);
  tree_->scrollTo(index);
  return true;
}

QStandardItem* DicomBrowserPane::selectedItem() const {
  const QModelIndex i = tree_->currentIndex();
  if (!i.isValid()) return nullptr;
  return model_.itemFromIndex(i.siblingAtColumn(kColName));
}

void DicomBrowserPane::updateButtons() {
  QStandardItem* item = selectedItem();
  const BrowserLevel level = item ? levelOf(item) : BrowserLevel::Patient;
  const bool studyOrSeries =
      item && level != BrowserLevel::Patient &&
      !(level == BrowserLevel::Series && item->data(kRoleSeriesUid).toString().isEmpty());
  removeButton_->setEnabled(item && level == BrowserLevel::Study);
  retrieveButton_->setEnabled(studyOrSeries);
  openButton_->setEnabled(isLocal() && studyOrSeries);
}

void DicomBrowserPane::applyThumbnails() {
  const QIcon empty = placeholderIcon();
  for (int p = 0; p < model_.rowCount(); ++p)
    for (int s = 0; s < model_.item(p)->rowCount(); ++s) {
      QStandardItem* study = model_.item(p)->child(s);
      for (int r = 0; r < study->rowCount(); ++r) {
        QStandardItem* series = study->child(r);
        const QString uid = series->data(kRoleSeriesUid).toString();
        if (uid.isEmpty()) continue;
        const QImage image = owner_.thumbnails().get(uid);
        // A series of a node shows a picture once it is in the database (retrieved).
        if (!image.isNull())
          series->setIcon(thumbnailIcon(image));
        else if (isLocal())
          series->setIcon(empty);
      }
    }
}

void DicomBrowserPane::renderMissingThumbnails() {
  if (thumbJob_) {  // one renderer at a time; it looks again when it ends
    thumbsAgain_ = true;
    return;
  }
  StudyDb* db = owner_.database(nullptr);
  if (!db) return;
  // The middle instance of each series without a thumbnail (its files listed here, on the
  // GUI thread's connection; the decoding runs on the job's thread).
  std::vector<std::pair<QString, std::string>> todo;
  for (int p = 0; p < model_.rowCount(); ++p)
    for (int s = 0; s < model_.item(p)->rowCount(); ++s) {
      QStandardItem* study = model_.item(p)->child(s);
      for (int r = 0; r < study->rowCount(); ++r) {
        const QString uid = study->child(r)->data(kRoleSeriesUid).toString();
        if (uid.isEmpty() || owner_.thumbnails().contains(uid)) continue;
        try {
          const std::vector<InstanceRecord> files = db->instances(uid.toStdString());
          if (files.empty()) continue;  // a node's series not retrieved (yet)
          todo.emplace_back(uid, files[files.size() / 2].path);
        } catch (const std::exception&) {
          owner_.thumbnails().putFailed(uid);
        }
      }
    }
  if (todo.empty()) return;
  ThumbnailCache* cache = &owner_.thumbnails();
  // Its own job, not the window's: thumbnails must not take the one slot of user work (an
  // import or a retrieve); BackgroundJob::runningCount still counts it (screenshots wait).
  auto* job = new BackgroundJob(tr("Series thumbnails"), [cache, todo](Progress& p) {
    for (std::size_t i = 0; i < todo.size(); ++i) {
      p.throwIfCanceled();
      const QImage image = renderThumbnail(todo[i].second, kThumbSize);
      image.isNull() ? cache->putFailed(todo[i].first) : cache->put(todo[i].first, image);
      p.setFraction(double(i + 1) / double(todo.size()));
    }
  });
  job->setParent(this);
  thumbJob_ = job;
  connect(job, &BackgroundJob::finished, this, [this, job] {
    job->deleteLater();
    thumbJob_ = nullptr;
    applyThumbnails();
    if (std::exchange(thumbsAgain_, false)) renderMissingThumbnails();
  });
  job->start();
}

void DicomBrowserPane::onDoubleClicked(const QModelIndex& index) {
  QStandardItem* item = model_.itemFromIndex(index.siblingAtColumn(kColName));
  if (!item) return;
  if (levelOf(item) == BrowserLevel::Patient) {
    tree_->setExpanded(index.siblingAtColumn(0), !tree_->isExpanded(index.siblingAtColumn(0)));
    return;
  }
  tree_->setCurrentIndex(index);
  isLocal() ? openSelected() : retrieveSelected();
}

void DicomBrowserPane::openSelected() {
  QStandardItem* item = selectedItem();
  if (!item || levelOf(item) == BrowserLevel::Patient) return;
  openLocalStudy(item->data(kRoleStudyUid).toString(), levelOf(item) == BrowserLevel::Series
                                                           ? item->data(kRoleSeriesUid).toString()
                                                           : QString());
}

void DicomBrowserPane::openLocalStudy(const QString& studyUid, const QString& seriesUid) {
  if (!seriesUid.isEmpty()) {
    openLocalSeries(seriesUid);
    return;
  }
  QString why;
  StudyDb* db = owner_.database(&why);
  std::optional<StudyRecord> study;
  if (db) study = db->study(studyUid.toStdString());
  if (!study || study->series.empty()) {
    owner_.showError(tr("Open study"), db ? tr("The study is not in the database.") : why);
    return;
  }
  // The series with the most instances: the volume, not a scout or a report.
  const SeriesRecord* best = &study->series.front();
  for (const SeriesRecord& s : study->series)
    if (s.instanceCount > best->instanceCount) best = &s;
  openLocalSeries(QString::fromStdString(best->seriesInstanceUid));
}

void DicomBrowserPane::openLocalSeries(const QString& seriesUid) {
  QString why;
  StudyDb* db = owner_.database(&why);
  std::vector<InstanceRecord> files;
  if (db) files = db->instances(seriesUid.toStdString());
  if (files.empty()) {
    owner_.showError(tr("Open series"),
                     db ? tr("The series has no instances in the database.") : why);
    return;
  }
  const QString path = QString::fromStdString(files.front().path);
  if (!QFileInfo::exists(path)) {
    owner_.showError(tr("Open series"),
                     tr("The file %1 of the series is gone (moved or deleted since it was "
                        "linked).")
                         .arg(QDir::toNativeSeparators(path)));
    return;
  }
  if (!owner_.ui().openPath) return;
  setStatus(tr("Opening %1...").arg(QDir::toNativeSeparators(path)));
  // The io reader reads the file's series from its folder (one series per storage folder).
  owner_.ui().openPath(path, [this](bool ok, const QString& error) {
    setStatus(ok ? tr("Opened.") : tr("Not opened: %1").arg(error));
  });
}

void DicomBrowserPane::importChosen(bool folder) {
  QStringList paths;
  if (folder) {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Import Folder"));
    if (!dir.isEmpty()) paths << dir;
  } else {
    paths = QFileDialog::getOpenFileNames(this, tr("Import Files"), {},
                                          tr("DICOM files (*.dcm *.DCM *);;All files (*)"));
  }
  if (paths.isEmpty()) return;
  QMessageBox box(QMessageBox::Question, tr("Import"),
                  tr("Copy the files into the database's storage, or link them where they are?"),
                  QMessageBox::Cancel, this);
  box.setInformativeText(
      tr("Copied files stay available when the originals go (removable "
         "media) and are deleted with the study; linked files take no "
         "space and stay where they are."));
  QPushButton* copy = box.addButton(tr("Copy into storage"), QMessageBox::AcceptRole);
  QPushButton* link = box.addButton(tr("Link in place"), QMessageBox::AcceptRole);
  box.setDefaultButton(copy);
  box.exec();
  if (box.clickedButton() != copy && box.clickedButton() != link) return;
  owner_.importPaths(
      paths, box.clickedButton() == copy ? ImportMode::Copy : ImportMode::Link,
      [this](const ImportResult& r) { setStatus(DicomBrowserUi::importSummary(r)); });
}

void DicomBrowserPane::removeSelected() {
  QStandardItem* item = selectedItem();
  if (!item || levelOf(item) != BrowserLevel::Study || !isLocal()) return;
  const QString uid = item->data(kRoleStudyUid).toString();
  if (owner_.ui().interactive &&
      QMessageBox::question(this, tr("Remove Study"),
                            tr("Remove the study \"%1\" from the database? Its copied files are "
                               "deleted; linked files stay where they are.")
                                .arg(item->text()),
                            QMessageBox::Yes | QMessageBox::Cancel,
                            QMessageBox::Cancel) != QMessageBox::Yes)
    return;
  // Deleting a large study's copies takes a while: in the background, on the worker's own
  // connection (StudyDb.h: one per thread), with the workstation's progress and one-job rule.
  const std::string file = owner_.databaseFile();
  owner_.startJob(
      tr("Removing a study from the database"),
      [file, uid](Progress& p) {
        p.setBusy("Removing the study and its copied files");
        StudyDb db(file);
        if (!db.removeStudy(uid.toStdString())) throw IoError("the study is no longer in " + file);
      },
      [this](bool ok, bool canceled, const QString& error) {
        if (!ok && !canceled) owner_.showError(tr("Remove Study"), error);
        if (canceled && !error.isEmpty()) setStatus(error);  // refused: another job runs
        emit owner_.databaseChanged({});
        if (ok) setStatus(tr("Study removed."));
      });
}

}  // namespace viren
