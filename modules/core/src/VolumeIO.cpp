#include "viren/core/VolumeIO.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "viren/core/Error.h"

namespace viren {

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}
}  // namespace

ExternalDataRefused::ExternalDataRefused(const std::string& header, const std::string& dataFile)
    : IoError("'" + header + "' names the data file '" + dataFile +
              "', outside the header's folder; it is not read unless you allow data files "
              "outside the folder (viren-cli --allow-external-data, or confirm in the "
              "workstation)"),
      header_(header),
      dataFile_(dataFile) {}

std::string resolveDataFile(const std::string& headerPath, const std::string& name,
                            const ReadOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path header = fs::absolute(headerPath, ec);
  const fs::path folder = header.parent_path();
  const fs::path given(name);
  const fs::path joined = given.is_absolute() ? given : folder / given;
  if (options.allowExternalData) return joined.string();
  // Inside means: the name is relative, has no '..' step, and (after symbolic links) still lies
  // in the header's folder.
  bool inside = !given.is_absolute();
  for (const auto& part : given)
    if (part == "..") inside = false;
  fs::path realData;
  if (inside) {
    const fs::path realFolder = fs::weakly_canonical(folder, ec);
    realData = fs::weakly_canonical(joined, ec);
    // Component by component (a prefix of the string would fail for the folder "/").
    const fs::path rel = realData.lexically_relative(realFolder);
    inside = !ec && !rel.empty() && rel != "." && *rel.begin() != "..";
  }
  if (!inside) throw ExternalDataRefused(headerPath, name);
  // The resolved file, so that a link changed after this check is not followed out.
  return realData.string();
}

const VolumeReader* findReader(const ReaderRegistry& readers, const std::string& path) {
  const VolumeReader* best = nullptr;
  int bestScore = 0;
  for (auto* r : readers.all()) {
    int score = 0;
    try {
      score = r->canRead(path);
    } catch (...) {
      score = 0;
    }
    if (score > bestScore) {
      bestScore = score;
      best = r;
    }
  }
  return best;
}

const VolumeWriter* findWriter(const WriterRegistry& writers, const std::string& path) {
  const std::string p = lower(path);
  const VolumeWriter* best = nullptr;
  std::size_t bestLen = 0;
  for (auto* w : writers.all())
    for (const auto& ext : w->extensions()) {
      const std::string e = lower(ext);
      if (p.size() > e.size() && p.compare(p.size() - e.size(), e.size(), e) == 0 &&
          e.size() > bestLen) {
        best = w;
        bestLen = e.size();
      }
    }
  return best;
}

Volume readVolume(const ReaderRegistry& readers, const std::string& path,
                  const Progress::Range& progress, const ReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("no such file or folder: " + path);
  const VolumeReader* reader = findReader(readers, path);
  if (!reader && std::filesystem::is_directory(path, ec)) {
    // Counted for the message, inside the job that reads: busy, canceled within 256 entries.
    progress.setBusy("Counting the files of " + path);
    std::size_t files = 0, entries = 0;
    for (auto it = std::filesystem::recursive_directory_iterator(path, ec);
         it != std::filesystem::recursive_directory_iterator() && files < 100000;
         it.increment(ec)) {
      if ((++entries & 255) == 0) progress.throwIfCanceled();
      files += it->is_regular_file(ec);
    }
    throw IoError("no DICOM files found in " + path + " (the folder holds " +
                  std::to_string(files) + " files, none of them DICOM)");
  }
  if (!reader) {
    std::string formats;
    for (auto* r : readers.all()) formats += (formats.empty() ? "" : ", ") + r->formatName();
    throw IoError("unknown format: no reader recognises " + path + " (supported: " + formats + ")");
  }
  Volume v = reader->read(path, progress, options);
  const std::string why = v.geometry().validate();
  if (!why.empty()) throw IoError(path + ": invalid geometry: " + why);
  if (v.metadata().sourcePath.empty()) v.metadata().sourcePath = path;
  if (v.metadata().sourceFormat.empty()) v.metadata().sourceFormat = reader->formatName();
  if (v.metadata().sourceFiles.empty() && !std::filesystem::is_directory(path, ec))
    v.metadata().sourceFiles = {path};
  return v;
}

void writeVolume(const WriterRegistry& writers, const Volume& volume, const std::string& path,
                 const Progress::Range& progress) {
  const VolumeWriter* writer = findWriter(writers, path);
  if (!writer) {
    std::string exts;
    for (auto* w : writers.all())
      for (const auto& e : w->extensions()) exts += (exts.empty() ? "" : ", ") + e;
    throw IoError("cannot tell the output format from " + path + " (use one of: " + exts + ")");
  }
  writer->write(volume, path, progress);
}

}  // namespace viren

namespace viren {

std::vector<std::string> volumeOutputFiles(const WriterRegistry& writers, const std::string& path) {
  const VolumeWriter* w = findWriter(writers, path);
  return w ? w->filesWritten(path) : std::vector<std::string>{path};
}

std::vector<std::string> sourceFilesOf(const Volume& volume) {
  const VolumeMetadata& md = volume.metadata();
  if (!md.sourceFiles.empty()) return md.sourceFiles;
  if (!md.sourcePath.empty()) return {md.sourcePath};
  return {};
}

}  // namespace viren
