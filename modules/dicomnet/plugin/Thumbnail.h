#pragma once
/// \file Thumbnail.h
/// Series thumbnails for the DICOM browser: one instance decoded with GDCM (every transfer
/// syntax GDCM reads, JPEG 2000 included), windowed by its Window Center/Width or else by the
/// image's min/max, scaled to fit a square; and a cache of them by Series Instance UID. QtGui
/// only; rendering runs on whatever thread calls it (the pane renders off the GUI thread).

#include <QHash>
#include <QImage>
#include <QString>
#include <mutex>
#include <string>

namespace viren::dicomnet {

/// The thumbnail of `file` (its first frame) fitting `size` x `size`; a null image with `why`
/// when the file has no image GDCM can decode (an Encapsulated PDF, corrupt pixel data).
QImage renderThumbnail(const std::string& file, int size, std::string* why = nullptr);

/// Thumbnails by series UID, shared by the GUI thread (lookups) and the renderer (inserts).
class ThumbnailCache {
 public:
  bool contains(const QString& seriesUid) const;
  /// The thumbnail, or a null image (not rendered yet, or failed: see failed()).
  QImage get(const QString& seriesUid) const;
  void put(const QString& seriesUid, const QImage& image);
  /// Remembers that the series has no thumbnail (so it is not rendered again).
  void putFailed(const QString& seriesUid);
  bool failed(const QString& seriesUid) const;
  void remove(const QString& seriesUid);

 private:
  mutable std::mutex mutex_;
  QHash<QString, QImage> images_;
};

}  // namespace viren::dicomnet
