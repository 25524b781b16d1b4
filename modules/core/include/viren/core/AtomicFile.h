#pragma once
/// \file AtomicFile.h
/// The one way VirEn writes a file: into a temporary file in the target's folder, every write
/// and the close checked, the data flushed to disk, then renamed over the target. A failed or
/// canceled write leaves an existing target as it was and removes its temporary file; the
/// error (IoError) says why ("No space left on device", "Read-only file system", ...).
///
/// Also the output-versus-input rule: an output never replaces a file the inputs were read from
/// (checkOutputsAgainstInputs), and outputs do not name the same file twice.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace viren {

/// A file being written atomically. Destroyed without commit(), it removes its temporary file.
/// A symbolic link is kept: the file it points to is replaced. An existing target that is not a
/// regular file (/dev/null, a FIFO) cannot be replaced by a rename and is written in place.
class AtomicFile {
 public:
  /// Creates the temporary file beside `target` (".<name>.tmp-XXXXXX"); throws IoError when
  /// the folder is missing or not writable.
  explicit AtomicFile(std::string target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends bytes; throws IoError with the system's reason when the write fails.
  void write(const void* data, std::size_t n);
  void write(std::string_view bytes) { write(bytes.data(), bytes.size()); }
  std::uint64_t bytesWritten() const { return written_; }

  /// Flushes, syncs and closes the temporary file and checks that it holds what was written
  /// (IoError otherwise, the temporary file removed). A writer of two files finishes both
  /// before committing either, so that a failure leaves both old files.
  void finish();
  /// finish(), then renames the temporary file over the target. Throws IoError (the target is
  /// untouched) on any failure.
  void commit();
  /// Removes the temporary file (also done by the destructor when not committed).
  void discard() noexcept;
  /// The files of one writer (a .nhdr or .mhd header and its data file; null entries are
  /// skipped): every one finished (synced and checked) before any is renamed, so a failure leaves
  /// all the old files.
  static void commitTogether(std::initializer_list<AtomicFile*> files);

  const std::string& target() const { return target_; }
  const std::string& tempPath() const { return temp_; }

 private:
  void fail(const std::string& what, int err);
  std::string target_;  // as the caller named it (messages)
  std::string real_;    // the file replaced (a link's target)
  std::string temp_;
  int fd_ = -1;
  std::uint64_t written_ = 0;
  bool direct_ = false;  // a device or FIFO written in place
  bool finished_ = false;
  bool committed_ = false;
};

/// Writes `bytes` to `path` atomically.
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// For third-party writers that take a file name (VTK, OpenCV, Qt's image writers): reserves a
/// temporary name beside `target`, lets `writeTo(tempPath)` write it (it throws or returns false
/// on failure), checks that the file exists, is at least `minBytes` long and that the folder
/// still had room (a full disk shows as a short file), syncs it and renames it over the target.
/// On failure the temporary file is removed and IoError says why. `what` names the output
/// ("mesh", "video") in messages.
void writeThroughTemporary(const std::string& target, const std::string& what,
                           const std::function<bool(const std::string& tempPath)>& writeTo,
                           std::uint64_t minBytes = 1);

/// Free bytes for an unprivileged writer in the folder of `path` (-1 when unknown).
std::int64_t freeBytesNear(const std::string& path);

/// True when `a` and `b` name the same file (same inode when both exist, else the same
/// normalised absolute path).
bool sameFile(const std::string& a, const std::string& b);

/// Refuses (IoError) outputs that would replace one of `inputs` ("... is the input ...") and
/// outputs that name the same file twice. `outputs` are every file the command will write
/// (e.g. a .nhdr header and its data file).
void checkOutputsAgainstInputs(const std::vector<std::string>& outputs,
                               const std::vector<std::string>& inputs);

/// The files among `inputs` that `outputs` would replace (for the GUI's question).
std::vector<std::string> inputsReplacedBy(const std::vector<std::string>& outputs,
                                          const std::vector<std::string>& inputs);

}  // namespace viren
