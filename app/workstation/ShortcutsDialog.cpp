#include "ShortcutsDialog.h"

#include <QAction>
#include <QDialogButtonBox>
#include <QHeaderView>
#include <QMenu>
#include <QMenuBar>
#include <QStringList>
#include <QTableWidget>
#include <QVBoxLayout>

#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

void collect(const QMenu* menu, const QString& path, QList<ShortcutEntry>& out) {
  for (const QAction* a : menu->actions()) {
    if (a->menu()) {
      collect(a->menu(), path + " > " + plainMenuText(a->text()), out);
      continue;
    }
    QStringList keys;
    for (const QKeySequence& k : a->shortcuts())
      if (!k.isEmpty()) keys << k.toString(QKeySequence::NativeText);
    if (!keys.isEmpty()) out.push_back({keys.join(", "), plainMenuText(a->text()), path});
  }
}

}  // namespace

QString plainMenuText(QString text) {
  // "&Undo Paint\tCtrl+Z": the mnemonic marker and a tab-separated accelerator text go.
  text = text.section('\t', 0, 0);
  return text.remove('&');
}

QList<ShortcutEntry> registeredShortcuts(const QMenuBar* bar) {
  QList<ShortcutEntry> out;
  for (const QAction* a : bar->actions())
    if (a->menu()) collect(a->menu(), plainMenuText(a->text()), out);
  return out;
}

ShortcutsDialog::ShortcutsDialog(const QMenuBar* bar, const std::vector<KeyHelpEntry*>& viewKeys,
                                 QWidget* parent)
    : QDialog(parent) {
  setObjectName("ShortcutsDialog");
  setWindowTitle(tr("Keyboard Shortcuts"));
  QList<ShortcutEntry> rows = registeredShortcuts(bar);
  for (const KeyHelpEntry* k : viewKeys) rows.push_back({k->keys, k->action, k->context});
  table_ = new QTableWidget(rows.size(), 3, this);
  table_->setObjectName("ShortcutsTable");
  table_->setHorizontalHeaderLabels({tr("Keys"), tr("Action"), tr("Menu")});
  table_->verticalHeader()->hide();
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  for (int r = 0; r < rows.size(); ++r) {
    table_->setItem(r, 0, new QTableWidgetItem(rows[r].keys));
    table_->setItem(r, 1, new QTableWidgetItem(rows[r].action));
    table_->setItem(r, 2, new QTableWidgetItem(rows[r].menu));
  }
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setStretchLastSection(true);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(table_);
  layout->addWidget(buttons);
  resize(620, 520);
}

}  // namespace viren
