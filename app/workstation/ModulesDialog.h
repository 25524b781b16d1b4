#pragma once
#include <QDialog>

namespace viren {
class PluginManager;
class ModuleContext;
struct UiContext;

/// Help > Modules: every plugin with its version, state, error and what it registered.
class ModulesDialog : public QDialog {
  Q_OBJECT
 public:
  ModulesDialog(const PluginManager& plugins, const ModuleContext& modules, const UiContext& ui,
                QWidget* parent = nullptr);
};
}  // namespace viren
