#pragma once
/// \file PathLoader.h
/// The PATH.json item loader the module registers (`viren --path FILE`, File > Open Item): reads
/// the file in a background job (path::readPathJson: the parameter ranges of the centerline
/// table) and publishes it as a PathItem through the undo stack ("Open path"), derived from the
/// active volume. The workstation knows none of this; it calls the loader registry.

#include <QString>
#include <functional>
#include <memory>

namespace viren {

class BackgroundJob;
class Study;
struct ItemLoader;
struct ItemSaver;

/// Reads `file` with `runJob` (which starts the job and owns it) and adds the path to `study`
/// undoably; `done(ok, error)` runs on the calling thread when it is over (error: why not).
void loadPathFile(Study& study, const std::function<void(BackgroundJob*)>& runJob,
                  const QString& file, std::function<void(bool ok, const QString& error)> done);

/// The loader entry (option "path") for the UI's ItemLoaderRegistry.
std::unique_ptr<ItemLoader> makePathLoader();
/// The saver entry for the workstation's Save Study Work: a PathItem as PATH.json with what the
/// item holds (points_mm, radius_mm, length_mm, preparation, skeleton branches), which the loader
/// reads back; the timings and graph counts of a fresh centerline are the pane's Save path.
std::unique_ptr<ItemSaver> makePathSaver();

}  // namespace viren
