#include "ModulesDialog.h"

#include <QDialogButtonBox>
#include <QHeaderView>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

#include "viren/core/ModuleInterface.h"
#include "viren/core/PluginManager.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {
// How many of a registry's entries a plugin registered (entries carry their owner's name).
template <typename R>
int countOwned(const R& registry, const std::string& owner) {
  int n = 0;
  for (const auto& e : registry.entries()) n += e.owner == owner;
  return n;
}
}  // namespace

ModulesDialog::ModulesDialog(const PluginManager& plugins, const ModuleContext& modules,
                             const UiContext& ui, QWidget* parent)
    : QDialog(parent) {
  setObjectName("ModulesDialog");
  setWindowTitle(tr("Modules"));
  auto* layout = new QVBoxLayout(this);
  const QStringList& paths = plugins.searchPaths();
  layout->addWidget(new QLabel(tr("Plugin folders: %1").arg(paths.join(", ")), this));
  // One row per plugin found, failed ones included: the dialog is where a user learns why a
  // plugin did not load.
  auto* table = new QTableWidget(static_cast<int>(plugins.plugins().size()), 6, this);
  table->setObjectName("ModulesTable");
  table->setHorizontalHeaderLabels(
      {tr("Module"), tr("Version"), tr("State"), tr("Provides"), tr("Error"), tr("Library")});
  int row = 0;
  for (const auto& s : plugins.plugins()) {
    const std::string owner = s->name.toStdString();
    QStringList provides;
    auto add = [&](int n, const QString& what) {
      if (n) provides << QString("%1 %2").arg(n).arg(what);
    };
    // What each plugin contributed: logic registries (ModuleContext) and UI registries
    // (UiContext).
    add(countOwned(modules.readers, owner), tr("readers"));
    add(countOwned(modules.writers, owner), tr("writers"));
    add(countOwned(modules.commands, owner), tr("commands"));
    add(countOwned(ui.panes, owner), tr("panes"));
    add(countOwned(ui.actions, owner), tr("actions"));
    add(countOwned(ui.tools, owner), tr("tools"));
    const QStringList cells = {
        s->name,        s->version,    pluginStateName(s->state), provides.join(", "),
        s->errorString, s->libraryPath};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      // Read-only cells: the dialog only reports.
      item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
      // Failed plugins in red.
      if (s->state == PluginState::Error) item->setForeground(QColor(200, 40, 40));
      item->setToolTip(s->description);
      table->setItem(row, c, item);
    }
    ++row;
  }
  table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  // The library path, the longest cell, takes the remaining width.
  table->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
  resize(900, 320);
}

}  // namespace viren
