#include "IoModule.h"

#include "IoCommands.h"
#include "viren/io/DicomSeriesReader.h"
#include "viren/io/MetaImageFormat.h"
#include "viren/io/NiftiFormat.h"
#include "viren/io/NrrdFormat.h"
#include "viren/io/VtiFormat.h"

namespace viren {

// Registers the volume formats VirEn reads and writes, and the CLI commands built on them.
// Readers are chosen per file by their canRead score (content beats name), not by this order.
void IoModule::initialize(ModuleContext& c, const std::string& name) {
  c.readers.add(name, std::make_unique<io::DicomSeriesReader>());
  c.readers.add(name, std::make_unique<io::NiftiReader>());
  c.readers.add(name, std::make_unique<io::NrrdReader>());
  c.readers.add(name, std::make_unique<io::MetaImageReader>());
  c.readers.add(name, std::make_unique<io::VtiReader>());
  c.writers.add(name, std::make_unique<io::NrrdWriter>());
  c.writers.add(name, std::make_unique<io::NiftiWriter>());
  c.writers.add(name, std::make_unique<io::MetaImageWriter>());
  c.writers.add(name, std::make_unique<io::VtiWriter>());
  c.commands.add(name, makeInfoCommand());
  c.commands.add(name, makeConvertCommand());
  c.commands.add(name, makePhantomCommand());
}

}  // namespace viren
