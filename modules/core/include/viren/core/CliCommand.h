#pragma once
/// \file CliCommand.h
/// A `viren-cli` sub-command that a module registers. Exit codes: 0 success, 2 bad input or
/// bad arguments (message on stderr), 1 unexpected internal failure.

#include <iosfwd>
#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/Registry.h"

namespace viren {

class ModuleContext;

struct CliContext {
  std::ostream& out;
  std::ostream& err;
  ModuleContext& modules;
  Progress& progress;  ///< commands report here; viren-cli prints it on stderr
  std::string command = {};  ///< the command's name, for messages ("viren-cli info: ...")
};

class CliCommand {
 public:
  virtual ~CliCommand() = default;
  virtual std::string name() const = 0;
  /// One line for `viren-cli --help`.
  virtual std::string summary() const = 0;
  /// Full usage text for `viren-cli NAME --help`.
  virtual std::string usage() const = 0;
  /// Runs with the arguments after the command name.
  virtual int run(const std::vector<std::string>& args, CliContext& ctx) const = 0;
};

using CommandRegistry = Registry<CliCommand>;

class Volume;

/// Reads a command's input volume with the context's readers (readVolume) and prints each
/// warning the reader recorded (metadata().extra["warning"], e.g. a NaN spacing taken as 1 mm,
/// non-perpendicular axes, a missing Pixel Spacing) on ctx.err as one line
/// "viren-cli COMMAND: warning: ...". Every command that reads a volume goes through it.
Volume readInputVolume(CliContext& ctx, const std::string& path,
                       const Progress::Range& progress);
/// The printing half of readInputVolume (for a volume read some other way).
void printReadWarnings(CliContext& ctx, const Volume& volume);

/// Exit codes shared by every command.
enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitBadInput = 2 };

}  // namespace viren
