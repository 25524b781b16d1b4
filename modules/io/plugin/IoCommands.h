#pragma once
#include <memory>

#include "viren/core/CliCommand.h"

namespace viren {
class Volume;

/// `viren-cli info FILE_OR_DICOM_DIR`: geometry and metadata as JSON.
std::unique_ptr<CliCommand> makeInfoCommand();
/// `viren-cli convert IN OUT`: converts between the supported formats.
std::unique_ptr<CliCommand> makeConvertCommand();
/// `viren-cli phantom KIND -o OUT`: writes a synthetic CT phantom.
std::unique_ptr<CliCommand> makePhantomCommand();

/// The JSON text `info` prints for a volume (also used by tests and other commands).
std::string volumeInfoJson(const Volume& v);
}  // namespace viren
