#include "viren/ui/StudyPane.h"

#include <QHeaderView>
#include <QInputDialog>
#include <QMenu>
#include <QMessageBox>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "viren/core/Study.h"
#include "viren/core/Volume.h"

namespace viren {

StudyPane::StudyPane(Study& study, QWidget* parent) : QWidget(parent), study_(study) {
  setObjectName("StudyPane");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  tree_ = new QTreeWidget(this);
  tree_->setHeaderLabels({tr("Item"), tr("Type"), tr("Details")});
  tree_->setRootIsDecorated(false);
  tree_->setContextMenuPolicy(Qt::CustomContextMenu);
  tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(tree_);
  connect(&study_, &Study::itemAdded, this, &StudyPane::rebuild);
  connect(&study_, &Study::itemRemoved, this, &StudyPane::rebuild);
  connect(&study_, &Study::itemChanged, this, &StudyPane::rebuild);
  connect(&study_, &Study::activeVolumeChanged, this, &StudyPane::rebuild);
  connect(tree_, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* it) {
    const ItemId id = idOf(it);
    if (study_.itemAs<VolumeItem>(id)) study_.setActiveVolume(id);
  });
  connect(tree_, &QTreeWidget::customContextMenuRequested, this, &StudyPane::showContextMenu);
  rebuild();
}

ItemId StudyPane::idOf(QTreeWidgetItem* item) const {
  return item ? item->data(0, Qt::UserRole).toULongLong() : 0;
}

void StudyPane::rebuild() {
  tree_->clear();
  for (const auto& item : study_.items()) {
    auto* row = new QTreeWidgetItem(tree_);
    row->setData(0, Qt::UserRole, QVariant::fromValue<qulonglong>(item->id()));
    row->setText(0, QString::fromStdString(item->name()));
    row->setText(1, QString::fromStdString(item->typeName()));
    QString details;
    if (auto v = std::dynamic_pointer_cast<VolumeItem>(item)) {
      const ImageGeometry& g = v->volume()->geometry();
      details = QString("%1 x %2 x %3, %4 x %5 x %6 mm, %7")
                    .arg(g.dimensions[0])
                    .arg(g.dimensions[1])
                    .arg(g.dimensions[2])
                    .arg(g.spacing[0], 0, 'g', 4)
                    .arg(g.spacing[1], 0, 'g', 4)
                    .arg(g.spacing[2], 0, 'g', 4)
                    .arg(QString::fromStdString(scalarTypeName(v->volume()->scalarType())));
    }
    row->setText(2, details);
    const Provenance& p = item->provenance();
    QString tip = QString::fromStdString(p.operation);
    for (ItemId src : p.sources)
      if (auto s = study_.item(src)) tip += "\nfrom: " + QString::fromStdString(s->name());
    if (!p.parameters.empty()) tip += "\n" + QString::fromStdString(p.parameters);
    for (int c = 0; c < 3; ++c) row->setToolTip(c, tip);
    if (item->id() == study_.activeVolume()) {
      QFont f = row->font(0);
      f.setBold(true);
      row->setFont(0, f);
      tree_->setCurrentItem(row);
    }
  }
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
    if (ok && !name.trimmed().isEmpty())
      study_.renameItemUndoable(id, name.trimmed().toStdString());
  });
  menu.addAction(tr("Delete"), this, [this, id] { study_.removeItemUndoable(id); });
  menu.exec(tree_->viewport()->mapToGlobal(pos));
}

}  // namespace viren
