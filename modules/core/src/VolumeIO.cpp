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
                  const Progress::Range& progress) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("no such file or folder: " + path);
  const VolumeReader* reader = findReader(readers, path);
  if (!reader && std::filesystem::is_directory(path, ec)) {
    std::size_t files = 0;
    for (auto it = std::filesystem::recursive_directory_iterator(path, ec);
         it != std::filesystem::recursive_directory_iterator() && files < 100000; it.increment(ec))
      files += it->is_regular_file(ec);
    throw IoError("no DICOM files found in " + path + " (the folder holds " +
                  std::to_string(files) + " files, none of them DICOM)");
  }
  if (!reader) {
    std::string formats;
    for (auto* r : readers.all()) formats += (formats.empty() ? "" : ", ") + r->formatName();
    throw IoError("unknown format: no reader recognises " + path + " (supported: " + formats +
                  ")");
  }
  Volume v = reader->read(path, progress);
  const std::string why = v.geometry().validate();
  if (!why.empty()) throw IoError(path + ": invalid geometry: " + why);
  if (v.metadata().sourcePath.empty()) v.metadata().sourcePath = path;
  if (v.metadata().sourceFormat.empty()) v.metadata().sourceFormat = reader->formatName();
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
