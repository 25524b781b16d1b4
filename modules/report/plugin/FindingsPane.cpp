#include "FindingsPane.h"

#include <QAction>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QInputDialog>
#include <QMessageBox>
#include <QPainter>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "FindingDialog.h"
#include "FindingsPresenter.h"
#include "viren/core/Study.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

constexpr int kThumbHeight = 40;

QPushButton* button(const QString& text, const QString& name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  return b;
}

/// The key images side by side, kThumbHeight high (null without any).
QPixmap thumbnails(const FindingData& d) {
  std::vector<QImage> images;
  int width = 0;
  for (const KeyImage& k : d.keyImages) {
    QImage image;
    if (!image.loadFromData(reinterpret_cast<const uchar*>(k.png.data()),
                            static_cast<int>(k.png.size()), "PNG"))
      continue;
    images.push_back(image.scaledToHeight(kThumbHeight, Qt::SmoothTransformation));
    width += images.back().width() + 2;
  }
  if (images.empty()) return {};
  QPixmap out(width, kThumbHeight);
  out.fill(Qt::transparent);
  QPainter p(&out);
  int x = 0;
  for (const QImage& image : images) {
    p.drawImage(x, 0, image);
    x += image.width() + 2;
  }
  return out;
}

}  // namespace

FindingsPane::FindingsPane(UiContext& ui, FindingsPresenter& presenter, QWidget* parent)
    : QWidget(parent), ui_(ui), presenter_(presenter) {
  setObjectName("FindingsPane");
  auto* layout = new QVBoxLayout(this);
  table_ = new QTableWidget(0, Count, this);
  table_->setObjectName("FindingsTable");
  table_->setHorizontalHeaderLabels({tr("#"), tr("Category"), tr("Along path (mm)"),
                                     tr("Size (mm)"), tr("Confidence"), tr("Note"),
                                     tr("Key images")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(kThumbHeight + 6);
  table_->setIconSize(QSize(6 * kThumbHeight, kThumbHeight));
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table_, 1);
  auto* row = new QHBoxLayout;
  auto* edit = button(tr("Edit..."), "EditFindingButton", this);
  auto* del = button(tr("Delete"), "DeleteFindingButton", this);
  auto* categories = button(tr("Categories..."), "FindingCategoriesButton", this);
  categories->setToolTip(tr("The categories offered for findings"));
  row->addWidget(edit);
  row->addWidget(del);
  row->addWidget(categories);
  layout->addLayout(row);

  auto* delAction = new QAction(tr("Delete finding"), table_);
  delAction->setShortcut(QKeySequence::Delete);
  delAction->setShortcutContext(Qt::WidgetShortcut);
  table_->addAction(delAction);
  connect(delAction, &QAction::triggered, this, &FindingsPane::deleteSelected);
  connect(del, &QPushButton::clicked, this, &FindingsPane::deleteSelected);
  connect(edit, &QPushButton::clicked, this, [this] { editFinding(); });
  connect(categories, &QPushButton::clicked, this, &FindingsPane::editCategories);
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int r, int) {
    editFinding(table_->item(r, Number)->data(Qt::UserRole).toULongLong());
  });
  // A row selected: the camera flies back to the finding's view, the crosshair onto its point.
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (refreshing_) return;
    const auto ids = selectedIds();
    if (ids.size() != 1) return;
    presenter_.setSelected(ids.front());
    auto f = presenter_.study().itemAs<FindingItem>(ids.front());
    if (!f) return;
    presenter_.flyTo(f->id());
    // After the camera, which the slice views follow: the crosshair is on the finding.
    ui_.viewer.setCrosshair(f->data().pointMm);
  });
  // Queued: a change made from a cell's signal must not replace that cell while Qt uses it.
  connect(&presenter_, &FindingsPresenter::changed, this, &FindingsPane::refresh,
          Qt::QueuedConnection);
  connect(&presenter_, &FindingsPresenter::selectionChanged, this, &FindingsPane::refresh,
          Qt::QueuedConnection);
  refresh();
}

void FindingsPane::refresh() {
  refreshing_ = true;
  const auto rows = presenter_.rows();
  const auto items = presenter_.findings();
  table_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const FindingRow& f = rows[r];
    const QStringList texts = {
        QString::number(f.number),  f.category, f.along, f.size, f.confidence,
        f.note.section('\n', 0, 0), QString()};
    for (int c = 0; c < Count; ++c) {
      auto* it = new QTableWidgetItem(texts[c]);
      it->setData(Qt::UserRole, QVariant::fromValue<qulonglong>(f.id));
      it->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
      if (c == Category) it->setForeground(f.color);
      if (c == Note) it->setToolTip(f.note);
      if (c == Images) {
        const QPixmap thumbs = thumbnails(items[r]->data());
        if (!thumbs.isNull()) it->setData(Qt::DecorationRole, thumbs);
        it->setToolTip(tr("%n key image(s)", nullptr, f.keyImages));
      }
      table_->setItem(r, c, it);
    }
  }
  table_->clearSelection();
  for (int r = 0; r < static_cast<int>(rows.size()); ++r)
    if (rows[r].id == presenter_.selected()) table_->selectRow(r);
  refreshing_ = false;
}

std::vector<ItemId> FindingsPane::selectedIds() const {
  std::vector<ItemId> ids;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows())
    ids.push_back(table_->item(i.row(), Number)->data(Qt::UserRole).toULongLong());
  return ids;
}

void FindingsPane::deleteSelected() {
  try {
    for (ItemId id : selectedIds()) presenter_.remove(id);
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Delete finding"), QString::fromUtf8(e.what()));
  }
}

void FindingsPane::editFinding(ItemId id) {
  if (id == 0) {
    const auto ids = selectedIds();
    if (ids.size() != 1) {
      QMessageBox::information(this, tr("Edit finding"), tr("Select one finding in the table."));
      return;
    }
    id = ids.front();
  }
  auto f = presenter_.study().itemAs<FindingItem>(id);
  if (!f) return;
  FindingDialog dialog(f->data(), FindingsPresenter::categories(), presenter_.rulers(), this);
  if (dialog.exec() != QDialog::Accepted) return;
  const FindingData after = dialog.result();
  if (after == f->data()) return;  // nothing changed: no undo step
  try {
    presenter_.edit(id, after, tr("Edit %1").arg(QString::fromStdString(f->name())));
  } catch (const std::exception& e) {
    QMessageBox::warning(this, tr("Edit finding"), QString::fromUtf8(e.what()));
  }
}

void FindingsPane::editCategories() {
  bool ok = false;
  const QString text = QInputDialog::getMultiLineText(
      this, tr("Finding categories"),
      tr("One category per line (an empty list restores the defaults):"),
      FindingsPresenter::categories().join('\n'), &ok);
  if (ok) FindingsPresenter::setCategories(text.split('\n'));
}

}  // namespace viren
