#pragma once
/// \file LabelMapLoader.h
/// Loading a label map into the study: what the Segmentation pane's Load button does and what
/// the module registers as the workstation's "labelmap" item loader (`viren --labelmap FILE`).
/// The file is read in a background job (seg::loadLabelMap: seg.nrrd segment names and colours
/// kept), checked against the active volume's grid and added undoably ("Load label map"),
/// derived from that volume.

#include <QString>
#include <functional>
#include <memory>

#include "viren/core/VolumeIO.h"

namespace viren {

class BackgroundJob;
class Study;
struct ItemLoader;
struct ItemSaver;

/// What a load came to, on the calling thread.
struct LabelMapLoadResult {
  bool ok = false;
  /// Canceled, or refused because other work runs (the status bar says so): no box needed.
  bool canceled = false;
  QString error;  ///< why not
  /// When the header names a data file outside its folder and the options do not allow it: that
  /// file (the pane asks and loads again with allowExternalData).
  QString externalDataFile;
};
using LabelMapLoaded = std::function<void(const LabelMapLoadResult&)>;

void loadLabelMapFile(Study& study, const std::function<void(BackgroundJob*)>& runJob,
                      const QString& file, const ReadOptions& options, LabelMapLoaded done);

/// The loader entry (option "labelmap") for the UI's ItemLoaderRegistry.
std::unique_ptr<ItemLoader> makeLabelMapLoader();
/// The saver entry for the workstation's Save Study Work: a label map as .seg.nrrd with its
/// segment names and colours (seg::saveLabelMap), as the pane's Save button writes it.
std::unique_ptr<ItemSaver> makeLabelMapSaver();

}  // namespace viren
