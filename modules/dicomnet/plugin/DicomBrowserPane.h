#pragma once
/// \file DicomBrowserPane.h
/// The DICOM Browser pane: a source (the local study database or a PACS node), the search,
/// date and modality filters, the patient / study / series tree (BrowserModel.h) with series
/// thumbnails, and the actions of the source: Import Folder / Import Files / Remove Study /
/// Refresh for the database, Query / Retrieve for a node; Open (or a double click) opens a
/// series, or a study's largest series, in the workstation.

#include <QPointer>
#include <QStandardItemModel>
#include <QWidget>
#include <optional>

#include "BrowserModel.h"

class QComboBox;
class QDateEdit;
class QLabel;
class QLineEdit;
class QPushButton;
class QTimer;
class QToolButton;
class QTreeView;

namespace viren {

class BackgroundJob;
class DicomBrowserUi;

class DicomBrowserPane : public QWidget {
  Q_OBJECT
 public:
  DicomBrowserPane(DicomBrowserUi& owner, QWidget* parent = nullptr);
  ~DicomBrowserPane() override;

  QStandardItemModel& model() { return model_; }
  bool isLocal() const;
  /// The source combo's entries again (after the nodes changed), keeping the choice.
  void reloadSources();
  /// Lists the database's studies with the filters (the local source).
  void refreshLocal();
  /// C-FIND of the filters at the chosen node, in a job (the PACS source).
  void query();
  /// C-GET / C-MOVE of the selected study or series into the database, in a job.
  void retrieveSelected();
  /// Opens the selected series (a study: its largest series) from the database.
  void openSelected();
  /// Removes the selected study from the database (asks first when interactive).
  void removeSelected();
  /// Selects the study row of `studyUid` (local source), expanded.
  bool selectStudy(const QString& studyUid);
  dicomnet::BrowserFilter filter() const;

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  void buildUi();
  void sourceChanged();
  void filtersChanged();
  void datePresetChanged();
  void updateButtons();
  void onExpanded(const QModelIndex& index);
  void onDoubleClicked(const QModelIndex& index);
  void importChosen(bool folder);
  /// Opens the first instance of a local series (its folder's series opens).
  void openLocalSeries(const QString& seriesUid);
  void openLocalStudy(const QString& studyUid, const QString& seriesUid);
  QStandardItem* selectedItem() const;
  void setStatus(const QString& text);
  /// Thumbnails: cached ones as icons now, the missing ones rendered in a background job.
  void applyThumbnails();
  void renderMissingThumbnails();
  void fitColumns();

  DicomBrowserUi& owner_;
  QStandardItemModel model_;
  QComboBox* source_ = nullptr;
  QLineEdit* search_ = nullptr;
  QComboBox* datePreset_ = nullptr;
  QDateEdit* from_ = nullptr;
  QDateEdit* to_ = nullptr;
  QComboBox* modality_ = nullptr;
  QTreeView* tree_ = nullptr;
  QPushButton* queryButton_ = nullptr;
  QPushButton* retrieveButton_ = nullptr;
  QPushButton* openButton_ = nullptr;
  QToolButton* importButton_ = nullptr;
  QPushButton* removeButton_ = nullptr;
  QPushButton* openRetrieved_ = nullptr;
  QLabel* status_ = nullptr;
  QTimer* searchTimer_ = nullptr;
  QPointer<BackgroundJob> thumbJob_;
  bool thumbsAgain_ = false;
  bool shownOnce_ = false;
  bool localDirty_ = true;
  QStringList pendingSelect_;
  /// What the last retrieve brought (for "Open").
  QString retrievedStudy_, retrievedSeries_;
};

}  // namespace viren
