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
  if (fs::is_directory(target, ec)) throw IoError("cannot write '" + target + "': it is a folder");
  const std::string folder = folderOf(target);
  if (!fs::is_directory(folder, ec))
    throw IoError("cannot write '" + target + "': the folder " + folder + " does not exist");
  std::string suffix = "." + name;
  if (suffix.size() > 200) {
    const std::string tail = name.substr(name.size() - 24);
    const auto dot = tail.find('.');
    suffix = dot == std::string::npos ? std::string() : tail.substr(dot);
  }
  std::string tmpl = folder + "/.viren-XXXXXX" + suffix;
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
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  (void)::fchmod(fd, mode);
  tempOut = tmpl;
  return fd;
}

/// Renames `temp` over `target` and syncs the folder so the rename survives a crash.
void renameOver(const std::string& temp, const std::string& target) {
  if (::rename(temp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    throw IoError("cannot write '" + target + "': renaming the finished file failed (" +
                  reason(err) + ")");
  }
  const int dfd = ::open(folderOf(target).c_str(), O_RDONLY | O_DIRECTORY);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

/// The file a write to `target` should replace: a symbolic link's target (the link stays a
/// link), else the target itself.
std::string realTarget(const std::string& target) {
  std::error_code ec;
  if (!fs::is_symlink(target, ec)) return target;
  const fs::path link = fs::read_symlink(target, ec);
  if (ec) return target;
  return (link.is_absolute() ? link : fs::path(target).parent_path() / link).string();
}

/// True for an existing target that is not a regular file (a device such as /dev/null, a FIFO):
/// written in place, since it cannot be replaced by renaming.
bool isSpecialFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

}  // namespace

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

AtomicFile::~AtomicFile() {
  if (!committed_) discard();
}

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
    const std::size_t piece = std::min<std::size_t>(n, 1u << 30);
    const ssize_t w = ::write(fd_, p, piece);
    if (w < 0) {
      if (errno == EINTR) continue;
      fail("writing", errno);
    }
    if (w == 0) fail("writing", ENOSPC);
    p += w;
    n -= static_cast<std::size_t>(w);
    written_ += static_cast<std::uint64_t>(w);
  }
}

void AtomicFile::finish() {
  if (finished_) return;
  if (fd_ < 0) throw IoError("cannot write '" + target_ + "': the file is already closed");
  if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS) fail("flushing to disk", errno);
  if (!direct_) {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) fail("checking the written file", errno);
    if (static_cast<std::uint64_t>(st.st_size) != written_) fail("writing", ENOSPC);
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) fail("closing", errno);
  finished_ = true;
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
  if (!temp_.empty() && !committed_ && !direct_) ::unlink(temp_.c_str());
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicFile f(path);
  f.write(bytes);
  f.commit();
}

void writeThroughTemporary(const std::string& target, const std::string& what,
                           const std::function<bool(const std::string& tempPath)>& writeTo,
                           std::uint64_t minBytes) {
  const std::string real = realTarget(target);
  if (isSpecialFile(real))
    throw IoError("cannot write the " + what + " '" + target + "': not a regular file");
  std::string temp;
  const int fd = makeTemporary(real, temp);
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
    throw;
  } catch (const std::exception& e) {
    failWith(e.what());
  }
  if (!ok) {
    const std::int64_t room = freeBytesNear(target);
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
  if (static_cast<std::uint64_t>(st.st_size) < minBytes)
    failWith("the written file is too short (" + std::to_string(st.st_size) +
             " bytes; the disk may be full)");
  renameOver(temp, real);
  cleanup.keep = true;
}

std::int64_t freeBytesNear(const std::string& path) {
  struct statvfs s {};
  if (::statvfs(folderOf(path).c_str(), &s) != 0) return -1;
  return static_cast<std::int64_t>(s.f_bavail) * static_cast<std::int64_t>(s.f_frsize);
}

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
