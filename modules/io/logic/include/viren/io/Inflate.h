#pragma once
/// \file Inflate.h
/// Whole-buffer gzip / zlib helpers for data that is already in memory (small headers, test
/// data, MetaImage's CompressedData when written). Reading a volume's compressed voxels from a
/// file does not come here: GzipStream.h inflates those straight into the volume.
///
/// Every function throws viren::IoError with a message meant for the user.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "viren/core/Progress.h"

namespace viren::io {

/// True when the bytes start with the gzip magic (1f 8b).
bool isGzip(std::string_view bytes);

/// Incremental gzip / zlib decompression (the wrapper is detected; concatenated gzip members are
/// followed). The output grows as data arrives: nothing of a declared size is allocated up front.
class Inflater {
 public:
  /// `compressed` must stay alive while the Inflater is used. `what` names the data in messages.
  Inflater(std::string_view compressed, std::string what);
  ~Inflater();
  Inflater(const Inflater&) = delete;
  Inflater& operator=(const Inflater&) = delete;

  /// Appends decompressed bytes to `out` until out.size() == target or the stream ends. Throws
  /// IoError on corrupt data. Returns true when the target was reached.
  bool inflateTo(std::string& out, std::uint64_t target, const Progress::Range* progress = nullptr);

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// Decompresses exactly `expectedBytes` bytes (gzip or zlib) and stops there. Throws IoError when
/// the stream is corrupt or ends early ("compressed data ends after N of M bytes").
std::string inflateExactly(std::string_view compressed, std::uint64_t expectedBytes,
                           const std::string& what, const Progress::Range* progress = nullptr);

/// Compresses to gzip members of 1 MiB input each with libdeflate (GzipStream.h); `level` is
/// libdeflate's (1 fastest .. 12).
std::string gzipCompress(std::string_view data, int level = 1);
/// Compresses with a zlib wrapper (what MetaImage's CompressedData uses), libdeflate.
std::string zlibCompress(std::string_view data, int level = 1);

}  // namespace viren::io
