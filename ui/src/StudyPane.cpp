#include "viren/ui/StudyPane.h"

#include <QHeaderView>
#include <QInputDialog>
#include <QMenu>
#include <QMessageBox>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <map>

#include "viren/core/DerivedItems.h"
#include "viren/core/LabelMap.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

namespace viren {

StudyPane::StudyPane(Study& study, QWidget* parent) : QWidget(parent), study_(study) {
  setObjectName("StudyPane");
  // Room for an item's name at any window width; the presets give it a seventh of the width.
  setMinimumWidth(150);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  tree_ = new QTreeWidget(this);
  // Column 0 carries the item's id (Qt::UserRole), which is how a row finds its item again.
  tree_->setHeaderLabels({tr("Item"), tr("Type"), tr("Details")});
  tree_->setRootIsDecorated(true);
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);
  tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(tree_);
  // Any change rebuilds the whole tree: a study holds a handful of items, and a full rebuild
  // cannot get out of step with the study the way incremental edits could.
  connect(&study_, &Study::itemAdded, this, &StudyPane::rebuild);
  connect(&study_, &Study::itemRemoved, this, &StudyPane::rebuild);
  connect(&study_, &Study::itemChanged, this, &StudyPane::rebuild);
  connect(&study_, &Study::activeVolumeChanged, this, &StudyPane::rebuild);
  // Clicking a volume shows it in the views; clicking another item only selects its row.
  connect(tree_, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* it) {
    const ItemId id = idOf(it);
    if (study_.itemAs<VolumeItem>(id)) study_.setActiveVolume(id);
  });
  connect(tree_, &QTreeWidget::customContextMenuRequested, this, &StudyPane::showContextMenu);
  rebuild();
}

// 0 (no item) for a click on empty space.
ItemId StudyPane::idOf(QTreeWidgetItem* item) const {
  return item ? item->data(0, Qt::UserRole).toULongLong() : 0;
}

namespace {

/// What the Details column says about an item: the grid of a volume, what a derived item holds,
/// each number with its unit and what it measures (the same wording as the panes use).
QString detailsOf(const StudyItem& item) {
  if (auto* v = dynamic_cast<const VolumeItem*>(&item)) {
    const ImageGeometry& g = v->volume()->geometry();
    return QString("%1 x %2 x %3, %4 x %5 x %6 mm, %7")
        .arg(g.dimensions[0])
        .arg(g.dimensions[1])
        .arg(g.dimensions[2])
        .arg(g.spacing[0], 0, 'g', 4)
        .arg(g.spacing[1], 0, 'g', 4)
        .arg(g.spacing[2], 0, 'g', 4)
        .arg(QString::fromStdString(scalarTypeName(v->volume()->scalarType())));
  }
  if (auto* l = dynamic_cast<const LabelMapItem*>(&item))
    return StudyPane::tr("%n label(s)", nullptr, static_cast<int>(l->labels().size()));
  if (auto* s = dynamic_cast<const SeedsItem*>(&item))
    return StudyPane::tr("%n point(s)", nullptr, static_cast<int>(s->points().size()));
  if (auto* lu = dynamic_cast<const LumenItem*>(&item)) {
    const LumenParameters& p = lu->parameters();
    QString how = p.fillCavities ? StudyPane::tr("cavities filled") : StudyPane::tr("not filled");
    if (p.closeMm > 0) how += StudyPane::tr(", handles closed %1 mm").arg(p.closeMm, 0, 'g', 3);
    return StudyPane::tr("lumen %1 ml (%2)").arg(lu->volumeMl(), 0, 'f', 1).arg(how);
  }
  if (auto* su = dynamic_cast<const SurfaceItem*>(&item)) {
    // The mesh may not be there yet (a surface still being computed).
    const vtkIdType tris = su->mesh() ? su->mesh()->GetNumberOfPolys() : 0;
    // The area is kept in mm^2 and shown in cm^2.
    return StudyPane::tr("%1 triangles, %2 cm\u00b2, mesh encloses %3 ml")
        .arg(tris)
        .arg(su->areaMm2() / 100.0, 0, 'f', 1)
        .arg(su->enclosedVolumeMl(), 0, 'f', 1);
  }
  if (auto* pa = dynamic_cast<const PathItem*>(&item))
    return StudyPane::tr("%1 mm, %2 points")
        .arg(pa->data().lengthMm(), 0, 'f', 1)
        .arg(pa->data().pointsMm.size());
  return {};
}

}  // namespace

void StudyPane::rebuild() {
  tree_->clear();
  // The derivation tree: an item sits under the first item it was derived from (volume ->
  // label map -> lumen -> path, surface), or at the top when that is not in the study.
  std::map<ItemId, QTreeWidgetItem*> rows;
  for (const auto& item : study_.items()) {
    const auto& sources = item->provenance().sources;
    QTreeWidgetItem* parent = nullptr;
    if (!sources.empty()) {
      const auto it = rows.find(sources.front());
      // Items are in insertion order and sources are added before what derives from them, so the
      // parent's row normally exists already.
      if (it != rows.end()) parent = it->second;
    }
    auto* row = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(tree_);
    rows[item->id()] = row;
    row->setData(0, Qt::UserRole, QVariant::fromValue<qulonglong>(item->id()));
    row->setText(0, QString::fromStdString(item->name()));
    row->setText(1, QString::fromStdString(item->typeName()));
    row->setText(2, detailsOf(*item));
    const Provenance& p = item->provenance();
    // The tooltip tells how the item came about: the operation, its sources and its parameters.
    QString tip = QString::fromStdString(p.operation);
    for (ItemId src : p.sources)
      if (auto s = study_.item(src)) tip += "\nfrom: " + QString::fromStdString(s->name());
    if (!p.parameters.empty()) tip += "\n" + QString::fromStdString(p.parameters);
    for (int c = 0; c < 3; ++c) row->setToolTip(c, tip);
    if (item->id() == study_.activeVolume()) {
      QFont f = row->font(0);
      f.setBold(true);
      row->setFont(0, f);
      // Keeps the active volume's row selected across rebuilds.
      tree_->setCurrentItem(row);
    }
  }
  tree_->expandAll();
}

void StudyPane::showContextMenu(const QPoint& pos) {
  const ItemId id = idOf(tree_->itemAt(pos));
  auto item = study_.item(id);
  if (!item) return;
  QMenu menu(this);
  menu.addAction(tr("Rename..."), this, [this, id, item] {
    bool ok = false;
    const QString name = QInputDialog::getText(this, tr("Rename"), tr("Name:"), QLineEdit::Normal,
                                               QString::fromStdString(item->name()), &ok);
    // An empty name is refused silently: the item would have no visible row text.
    if (ok && !name.trimmed().isEmpty())
      study_.renameItemUndoable(id, name.trimmed().toStdString());
  });
  // Deleting an item deletes what was derived from it (a path without its lumen cannot be flown
  // through), in one undoable step; the menu says how many.
  const std::size_t derived = study_.descendantsOf(id).size();
  menu.addAction(derived ? tr("Delete with %n derived item(s)", nullptr, static_cast<int>(derived))
                         : tr("Delete"),
                 this, [this, id] { study_.removeItemWithDerivedUndoable(id); });
  menu.exec(tree_->viewport()->mapToGlobal(pos));
}

}  // namespace viren
