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
  Progress& progress;        ///< commands report here; viren-cli prints it on stderr
  std::string command = {};  ///< the command's name, for messages ("viren-cli info: ...")
  /// `viren-cli --allow-external-data`: detached data files outside the header's folder may be
  /// read (ReadOptions::allowExternalData).
  bool allowExternalData = false;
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
///
/// `outputs` are every file the command will write (volumeOutputs() expands a volume output
/// into its header and data file): an output that is the input, or a file the input was read
/// from (a .nhdr's data file, a slice of a DICOM series), or one of `otherInputs` (a PATH.json
/// read too), is refused with IoError (exit 2) - checked on the names before reading and on
/// the files actually read after.
Volume readInputVolume(CliContext& ctx, const std::string& path, const Progress::Range& progress,
                       const std::vector<std::string>& outputs = {},
                       const std::vector<std::string>& otherInputs = {});
/// Every file writing the volume `path` creates or replaces (for readInputVolume's outputs).
std::vector<std::string> volumeOutputs(const CliContext& ctx, const std::string& path);
/// The printing half of readInputVolume (for a volume read some other way).
void printReadWarnings(CliContext& ctx, const Volume& volume);

/// Exit codes shared by every command.
enum ExitCode : int { kExitOk = 0, kExitInternal = 1, kExitBadInput = 2 };

}  // namespace viren
