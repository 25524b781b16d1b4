#pragma once
/// \file MarkupsItems.h
/// Measurements in and out of the workstation as 3D Slicer markups (.mrk.json): the "markups"
/// item loader (`viren --markups FILE`, File > Open Item) and the "measurement" item saver of
/// Save Study Work, so measurements are opened like label maps and paths and never lost when a
/// study with unsaved work is closed.

#include <memory>
#include <string>
#include <vector>

#include "viren/core/Measurement.h"

namespace viren {

class Study;
struct ItemLoader;
struct ItemSaver;

/// Adds `measurements` to the study as one undo step ("Load markups"), each an item named as in
/// the file, derived from the active volume (when there is one), with `file` as provenance.
/// Returns how many were added.
std::size_t addMeasurements(Study& study, const std::vector<NamedMeasurement>& measurements,
                            const std::string& file);

/// The loader entry (option "markups"; order 30, after the label maps and paths).
std::unique_ptr<ItemLoader> makeMarkupsLoader();
/// The saver entry: a measurement item as a .mrk.json of its one markup (measure::writeMarkups,
/// through AtomicFile).
std::unique_ptr<ItemSaver> makeMeasurementSaver();

}  // namespace viren
