#pragma once
/// \file ModuleInterface.h
/// The interface every VirEn module plugin implements. Versioned IID: a plugin built against
/// another major version of this interface is refused with a message, never loaded.

#include <QtPlugin>

#include "viren/core/CliCommand.h"
#include "viren/core/VolumeIO.h"

namespace viren {

/// Registries a module fills in initialize(). Owned by the application (GUI or CLI).
class ModuleContext {
 public:
  ReaderRegistry readers;
  WriterRegistry writers;
  CommandRegistry commands;

  /// Removes everything `owner` registered.
  void removeOwnedBy(const std::string& owner) {
    readers.removeOwnedBy(owner);
    writers.removeOwnedBy(owner);
    commands.removeOwnedBy(owner);
  }
};

/// Lifecycle as in Qt Creator's ExtensionSystem: initialize() in dependency order,
/// extensionsInitialized() once all are initialized, aboutToShutdown() in reverse order.
class ModuleInterface {
 public:
  virtual ~ModuleInterface() = default;
  /// Registers what the module offers. `moduleName` is the name from its JSON metadata, to pass
  /// as owner to the registries. Throwing marks the module as failed with the message.
  virtual void initialize(ModuleContext& context, const std::string& moduleName) = 0;
  virtual void extensionsInitialized(ModuleContext&) {}
  virtual void aboutToShutdown() {}
};

}  // namespace viren

/// Major version 1 of the module interface. Bump the number on any incompatible change.
#define VIREN_MODULE_IID_BASE "org.viren.workstation.ModuleInterface"
#define VIREN_MODULE_IID VIREN_MODULE_IID_BASE "/1"
Q_DECLARE_INTERFACE(viren::ModuleInterface, VIREN_MODULE_IID)
