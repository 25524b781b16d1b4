#include "viren/core/AtomicFile.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "viren/core/Error.h"

namespace viren {

namespace fs = std::filesystem;

namespace {

std::string reason(int err) { return std::strerror(err); }

// A bare file name lives in the current directory; parent_path() would give "".
std::string folderOf(const std::string& target) {
  const fs::path p(target);
  return p.has_parent_path() ? p.parent_path().string() : std::string(".");
}

/// Creates "<folder>/.viren-XXXXXX.<name>": hidden, in the target's folder (so the rename is
/// atomic), ending like the target (writers that pick a container by extension still work).
/// A long name keeps only its extensions, so the temporary name stays within NAME_MAX.
int makeTemporary(const std::string& target, std::string& tempOut) {
  const fs::path p(target);
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw IoError("cannot write '" + target + "': not a file name");
  std::error_code ec;
  // Checked here, not left to rename(): its EISDIR would only come after the whole file had
  // been written.
  if (fs::is_directory(target, ec)) throw IoError("cannot write '" + target + "': it is a folder");
  const std::string folder = folderOf(target);
  if (!fs::is_directory(folder, ec))
    throw IoError("cannot write '" + target + "': the folder " + folder + " does not exist");
  std::string suffix = "." + name;
  // NAME_MAX is 255 bytes on the usual Linux file systems; ".viren-XXXXXX" takes 13 of them.
  if (suffix.size() > 200) {
    const std::string tail = name.substr(name.size() - 24);
    const auto dot = tail.find('.');
    suffix = dot == std::string::npos ? std::string() : tail.substr(dot);
  }
  std::string tmpl = folder + "/.viren-XXXXXX" + suffix;
  // mkstemps creates the file with O_EXCL and a random name, so two writers (or two saves of
  // one study) never share a temporary file.
  int fd = mkstemps(tmpl.data(), static_cast<int>(suffix.size()));
  if (fd < 0) {
    const int err = errno;
    throw IoError("cannot write '" + target + "': cannot create a file in " + folder + " (" +
                  reason(err) + ")");
  }
  // mkstemps makes the file 0600: give it the mode a plain create would (or the target's).
  struct stat st {};
  mode_t mode;
  if (::stat(target.c_str(), &st) == 0) {
    mode = st.st_mode & 07777;
  } else {
    // umask can only be read by setting it; restore it at once. (The umask is per process, so
    // another thread creating a file in between would briefly see 0.)
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  (void)::fchmod(fd, mode);
  tempOut = tmpl;
  return fd;
}

/// Renames `temp` over `target` and syncs the folder so the rename survives a crash.
// rename() within one folder is atomic: readers see either the old file or the complete new
// one, never a half-written file. That is why the temporary is made in the target's folder
// and not in /tmp, which may be another file system (rename would fail with EXDEV).
void renameOver(const std::string& temp, const std::string& target) {
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    throw IoError("cannot write '" + target + "': renaming the finished file failed (" +
                  reason(err) + ")");
  }
  const int dfd = ::open(folderOf(target).c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    // Best effort: some file systems do not support syncing a directory; the data itself was
    // synced before the rename.
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

/// The file a write to `target` should replace: a symbolic link's target (the link stays a
/// link), else the target itself.
std::string realTarget(const std::string& target) {
  std::error_code ec;
  // Renaming over the link itself would replace the link by a regular file and leave the file
  // it points to unchanged. Only one level of link is followed.
  if (!fs::is_symlink(target, ec)) return target;
  const fs::path link = fs::read_symlink(target, ec);
  if (ec) return target;
  return (link.is_absolute() ? link : fs::path(target).parent_path() / link).string();
}

/// True for an existing target that is not a regular file (a device such as /dev/null, a FIFO):
/// written in place, since it cannot be replaced by renaming.
// Only existing paths count; a target that does not exist yet is a regular file to be.
bool isSpecialFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

}  // namespace

// Writes go to a temporary file beside the target; the target is replaced only in commit(),
// so a crash, a full disk or an exception half-way leaves the old file intact.
AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  const std::string real = realTarget(target_);
  if (isSpecialFile(real)) {
    fd_ = ::open(real.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd_ < 0) {
      const int err = errno;
      throw IoError("cannot write '" + target_ + "': " + reason(err));
    }
    direct_ = true;
    return;
  }
  real_ = real;
  fd_ = makeTemporary(real_, temp_);
}

// An AtomicFile destroyed without commit() (an exception unwound past it) removes its
// temporary file: nothing is left behind and the target is untouched.
AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

// Discards first, so the temporary file is gone whatever the caller does with the exception.
void AtomicFile::fail(const std::string& what, int err) {
  discard();
  throw IoError("cannot write '" + target_ + "': " + what + " failed (" + reason(err) +
                "); the file was not written" +
                (fs::exists(target_) ? " and the existing one is unchanged" : ""));
}

void AtomicFile::write(const void* data, std::size_t n) {
  if (fd_ < 0) throw IoError("cannot write '" + target_ + "': the file is already closed");
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    // Linux write() transfers at most about 2 GiB per call; writing in 1 GiB pieces and looping
    // over short writes handles volumes of any size.
    const std::size_t piece = std::min<std::size_t>(n, 1u << 30);
    const ssize_t w = ::write(fd_, p, piece);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("writing", errno);
    }
    // A write that makes no progress would loop forever; treat it as a full disk.
    if (w == 0) fail("writing", ENOSPC);
    p += w;
    n -= static_cast<std::size_t>(w);
    written_ += static_cast<std::uint64_t>(w);
  }
}

void AtomicFile::finish() {
  if (finished_) return;
  if (fd_ < 0) throw IoError("cannot write '" + target_ + "': the file is already closed");
  // fsync before the rename: otherwise a crash could leave the new name pointing at a file
  // whose data never reached the disk. EINVAL/EROFS come from targets that cannot be synced
  // (pipes, devices, read-only mounts) and are not write errors.
  if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail("flushing to disk", errno);
  if (!direct_) {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) fail("checking the written file", errno);
    // A last check that every byte written reached the file before it replaces the target.
    if (static_cast<std::uint64_t>(st.st_size) != written_) fail("writing", ENOSPC);
  }
  const int fd = fd_;
  // Marked closed before close(): close must not be retried, even when it fails.
  fd_ = -1;
  if (::close(fd) != 0) fail("closing", errno);
  finished_ = true;
}

// A direct (special file) write has nothing to rename; committing only marks it done.
void AtomicFile::commitTogether(std::initializer_list<AtomicFile*> files) {
  for (AtomicFile* f : files)
    if (f) f->finish();
  for (AtomicFile* f : files)
    if (f) f->commit();
}

void AtomicFile::commit() {
  finish();
  if (!direct_) {
    try {
      renameOver(temp_, real_);
    } catch (...) {
      discard();
      throw;
    }
  }
  committed_ = true;
}

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  // noexcept: called from the destructor and from error paths; failures here are ignored.
  if (!temp_.empty() && !committed_ && !direct_) ::unlink(temp_.c_str());
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

// For writers that open the file themselves by name (the fly-through's video encoder): they write
// to the temporary path, and the result is checked (size, fsync) before it is renamed over the
// target. A writer that fails may leave a partial temporary file; the Cleanup removes it.
void writeThroughTemporary(const std::string& target, const std::string& what,
                           const std::function<bool(const std::string& tempPath)>& writeTo,
                           std::uint64_t minBytes) {
  const std::string real = realTarget(target);
  if (isSpecialFile(real))
    throw IoError("cannot write the " + what + " '" + target + "': not a regular file");
  std::string temp;
  const int fd = makeTemporary(real, temp);
  // Only the unique name is needed; the writer reopens the path itself.
  ::close(fd);
  struct Cleanup {
    std::string path;
    bool keep = false;
    ~Cleanup() {
      if (!keep) ::unlink(path.c_str());
    }
  } cleanup{temp};
  const bool existed = fs::exists(target);
  auto failWith = [&](const std::string& why) {
    throw IoError("cannot write the " + what + " '" + target + "': " + why +
                  "; the file was not written" +
                  (existed ? " and the existing one is unchanged" : ""));
  };
  bool ok = false;
  try {
    ok = writeTo(temp);
  } catch (const Canceled&) {
    // A user's cancel is not an error: it passes through unchanged (the Cleanup still removes
    // the temporary file).
    throw;
  } catch (const std::exception& e) {
    failWith(e.what());
  }
  if (!ok) {
    const std::int64_t room = freeBytesNear(target);
    // Many writers only return false; less than 1 MiB free near the target is the likely reason
    // and worth naming.
    failWith(room >= 0 && room < (1 << 20) ? "the writer failed (the disk is full)"
                                           : "the writer failed");
  }
  const int rfd = ::open(temp.c_str(), O_RDONLY);
  if (rfd < 0) failWith("the written file is missing (" + reason(errno) + ")");
  struct stat st {};
  const bool statOk = ::fstat(rfd, &st) == 0;
  const bool syncOk = ::fsync(rfd) == 0 || errno == EINVAL || errno == EROFS;
  const int syncErr = errno;
  ::close(rfd);
  if (!statOk) failWith("cannot check the written file");
  if (!syncOk) failWith("flushing to disk failed (" + reason(syncErr) + ")");
  // `minBytes` lets the caller state how large the result must at least be (e.g. the raw voxel
  // bytes), catching writers that stop silently at a full disk.
  if (static_cast<std::uint64_t>(st.st_size) < minBytes)
    failWith("the written file is too short (" + std::to_string(st.st_size) +
             " bytes; the disk may be full)");
  renameOver(temp, real);
  cleanup.keep = true;
}

// f_bavail, not f_bfree: the space an unprivileged process may use.
std::int64_t freeBytesNear(const std::string& path) {
  struct statvfs s {};
  if (::statvfs(folderOf(path).c_str(), &s) != 0) return -1;
  return static_cast<std::int64_t>(s.f_bavail) * static_cast<std::int64_t>(s.f_frsize);
}

// Two names of one file: by inode when both exist (hard links, symlinks, bind mounts),
// else by comparing normalised absolute paths, which is all that can be said about a file
// that does not exist yet.
bool sameFile(const std::string& a, const std::string& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) {
    const bool eq = fs::equivalent(a, b, ec);
    if (!ec) return eq;
  }
  const fs::path pa = fs::weakly_canonical(fs::absolute(a, ec), ec);
  const fs::path pb = fs::weakly_canonical(fs::absolute(b, ec), ec);
  return pa.lexically_normal() == pb.lexically_normal();
}

// The inputs a write would overwrite; the GUI asks about them (SaveGuard) where the CLI
// refuses (checkOutputsAgainstInputs).
std::vector<std::string> inputsReplacedBy(const std::vector<std::string>& outputs,
                                          const std::vector<std::string>& inputs) {
  std::vector<std::string> hit;
  for (const auto& in : inputs) {
    if (in.empty()) continue;
    for (const auto& out : outputs)
      if (!out.empty() && sameFile(out, in)) {
        hit.push_back(in);
        break;
      }
  }
  return hit;
}

// Refuses to overwrite any input (the first input is the one the user named; the others are
// files it is read from, e.g. a detached data file), and two outputs that would clobber each
// other within one run.
void checkOutputsAgainstInputs(const std::vector<std::string>& outputs,
                               const std::vector<std::string>& inputs) {
  for (const auto& out : outputs) {
    if (out.empty()) continue;
    for (const auto& in : inputs)
      if (!in.empty() && sameFile(out, in))
        throw IoError("refusing to write '" + out + "': it is " +
                      (sameFile(in, inputs.front()) ? std::string("the input")
                                                    : "a file the input '" + inputs.front() +
                                                          "' is read from ('" + in + "')") +
                      "; choose another output name");
  }
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = i + 1; j < outputs.size(); ++j)
      if (!outputs[i].empty() && !outputs[j].empty() && sameFile(outputs[i], outputs[j]))
        throw IoError("two outputs name the same file '" + outputs[i] +
                      "'; choose different names");
}

}  // namespace viren
