#pragma once
/// \file Session.h
/// A reading kept on disk: the `.viren` session file (docs/SESSION.md has the schema). One zip
/// archive (stored entries; deflated ones are read too) with a versioned JSON manifest,
/// `manifest.json`, and the items' files beside it:
/// - volumes by reference (the file, or the DICOM folder and Series Instance UID, with a
///   SHA-256 of every source file and the path relative to the session too), or embedded as NRRD
///   when the user asks (SaveOptions::embedVolumes);
/// - label maps (embedded NRRD with their label table), seeds, paths (PATH.json with their
///   preparation), measurements, findings with their key images (PNG entries);
/// - the workstation's state (`ui`: window layout, window/level, crosshair, the camera and
///   keyframes, ...), which the workstation's parts contribute as JSON (SessionStateEntry in
///   UiModuleInterface.h) and the core keeps as it is.
/// Derived items (the lumen and surface of a path) are not stored: the navigation prepares them
/// again from the path's mask and preparation.
///
/// Reading refuses a newer schema version with a message and migrates older ones. Writing goes
/// through AtomicFile: the archive is complete and checked (re-read) before it replaces the
/// old file; a failed write leaves the old file untouched and says why (IoError).
///
/// Threads: snapshotOf() runs on the GUI thread (it copies what an edit could change while the
/// write runs); writeSession() and readSession() run anywhere (a background job);
/// addToStudy() runs on the GUI thread.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "viren/core/Progress.h"
#include "viren/core/StudyItem.h"
#include "viren/core/VolumeIO.h"

namespace viren {

class Study;

namespace session {

/// The manifest's "schema_version" this build writes; readSession reads 1 .. this.
constexpr int kSchemaVersion = 1;
/// The manifest's "format" value: "viren-session".
inline constexpr const char* kFormatName = "viren-session";

struct SaveOptions {
  /// Embed every volume as NRRD in the archive instead of referencing its files (a session that
  /// travels without its study). Volumes without source files (derived ones) are always embedded.
  bool embedVolumes = false;
};

/// What is written: the study's items (deep copies of what edits change: label map voxels,
/// seeds, measurements, findings; volumes and paths are shared, they are never changed in
/// place), the active volume, and the workstation's state as one JSON object text.
struct Snapshot {
  std::vector<std::shared_ptr<const StudyItem>> items;
  /// The study id of each item (the copies are not in a study, so their own id() is 0). When
  /// it does not match `items` one for one, each item's id() is used, and items without one get
  /// fresh ids in the file.
  std::vector<ItemId> ids;
  ItemId activeVolume = 0;
  std::string uiJson = "{}";
};

/// Takes the snapshot of `study` (GUI thread). `uiJson` must be a JSON object text.
Snapshot snapshotOf(const Study& study, std::string uiJson = "{}");

/// Writes `snapshot` to `file` (any thread). Volumes are referenced or embedded as `options`
/// says; embedding needs a ".nrrd" writer in `writers`. Throws IoError (the old file is left as
/// it was), Canceled on cancel.
void writeSession(const Snapshot& snapshot, const std::string& file, const WriterRegistry& writers,
                  const SaveOptions& options, const Progress::Range& progress);

/// A session read from a file: new items (ids 0, not yet in a study) with the ids they had in
/// the file, and the references between them (provenance, a path's lumen, a finding's path and
/// ruler) still in the file's ids; addToStudy() maps them.
struct Loaded {
  struct Entry {
    ItemId fileId = 0;
    std::shared_ptr<StudyItem> item;
  };
  std::vector<Entry> items;
  ItemId activeVolume = 0;  ///< a file id
  std::string uiJson = "{}";
  int schemaVersionRead = kSchemaVersion;  ///< the file's own version (older ones migrated)
  /// Things the user should know (a referenced volume whose checksum differs, a volume found
  /// by its path relative to the session, an item of an unknown type skipped).
  std::vector<std::string> warnings;
};

/// Reads `file` (any thread): the manifest and every item, volumes through `readers` (from their
/// recorded path, else the path relative to the session file). Throws IoError with the reason:
/// not a session file, a corrupt archive or manifest, a newer schema version (the message names
/// both versions), a referenced volume that cannot be found or read. Canceled on cancel.
Loaded readSession(const std::string& file, const ReaderRegistry& readers,
                   const ReadOptions& readOptions, const Progress::Range& progress);

/// Whether `file` looks like a session (a zip whose manifest has format "viren-session"); never
/// throws. The workstation's and the CLI's open use it to tell a session from a volume.
bool isSessionFile(const std::string& file);

/// Adds the loaded items to `study` (not undoable; GUI thread) with new ids, rewrites the
/// references between them, sets the active volume, and returns file id -> study id (the
/// workstation's state uses it for the ids it names). The study's undo stack is marked clean.
std::map<ItemId, ItemId> addToStudy(Study& study, Loaded&& loaded);

}  // namespace session
}  // namespace viren
