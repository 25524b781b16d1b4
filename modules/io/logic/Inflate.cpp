#include "viren/io/Inflate.h"

#include <zlib.h>

#include <algorithm>

#include "viren/core/Error.h"
#include "viren/io/GzipStream.h"

namespace viren::io {

// ---------------------------------------------------------------------------------------------
// Compression
// ---------------------------------------------------------------------------------------------

// The gzip magic of RFC 1952; zlib streams (RFC 1950) have none, so they are told apart by
// the first two bytes alone.
bool isGzip(std::string_view bytes) {
  return bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f &&
         static_cast<unsigned char>(bytes[1]) == 0x8b;
}

/// zlib's state and the position in the caller's compressed bytes. zlib's avail_in is 32 bits,
/// so `consumed` counts what was handed over in pieces of at most 1 GiB.
struct Inflater::State {
  z_stream zs{};
  std::string_view input;
  std::size_t consumed = 0;  // bytes of input handed to zlib so far
  std::string what;
  bool ended = false;  // final stream end reached
};

Inflater::Inflater(std::string_view compressed, std::string what) : s_(std::make_unique<State>()) {
  s_->input = compressed;
  s_->what = std::move(what);
  // 15 + 32: accept both zlib and gzip wrappers.
  if (inflateInit2(&s_->zs, 15 + 32) != Z_OK)
    throw IoError(s_->what + ": cannot initialise decompression");
}

// inflateEnd releases zlib's window (32 KB) and state; safe after any error.
Inflater::~Inflater() { inflateEnd(&s_->zs); }

// The output grows with the data that really arrives, never by the size a header declares up
// front: a crafted header claiming gigabytes over a few bytes of input costs at most one
// chunk. Progress is the share of compressed input consumed.
bool Inflater::inflateTo(std::string& out, std::uint64_t target, const Progress::Range* progress) {
  State& s = *s_;
  constexpr std::size_t kMinChunk = 256u << 10;
  constexpr std::size_t kMaxChunk = 64u << 20;
  constexpr std::size_t kMaxInput = 1u << 30;  // avail_in is 32-bit: feed large input in pieces
  while (out.size() < target && !s.ended) {
    if (progress) {
      progress->throwIfCanceled();
      if (!s.input.empty())
        progress->setFraction(static_cast<double>(s.consumed - s.zs.avail_in) /
                              static_cast<double>(s.input.size()));
    }
    if (s.zs.avail_in == 0) {
      if (s.consumed >= s.input.size()) return false;  // the data ends before the target
      const std::size_t n = std::min(kMaxInput, s.input.size() - s.consumed);
      s.zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(s.input.data() + s.consumed));
      s.zs.avail_in = static_cast<uInt>(n);
      s.consumed += n;
    }
    // Grow geometrically, never beyond the target: memory follows the data that really arrives.
    const std::size_t old = out.size();
    const std::size_t chunk = static_cast<std::size_t>(
        std::min<std::uint64_t>(target - old, std::clamp(old, kMinChunk, kMaxChunk)));
    if (old + chunk > out.capacity())  // grow geometrically, but never past the target
      out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(
          target, std::max<std::uint64_t>(2 * out.capacity(), old + chunk))));
    out.resize(old + chunk);
    s.zs.next_out = reinterpret_cast<Bytef*>(out.data() + old);
    s.zs.avail_out = static_cast<uInt>(chunk);
    // The string is trimmed back to what zlib wrote: the unused tail of the chunk must not appear
    // as zero bytes in the output.
    const int rc = inflate(&s.zs, Z_NO_FLUSH);
    out.resize(old + (chunk - s.zs.avail_out));
    if (rc == Z_STREAM_END) {
      // Another gzip member may follow (concatenated .gz files); anything else ends the data.
      const std::size_t pos = s.consumed - s.zs.avail_in;
      if (isGzip(s.input.substr(pos))) {
        if (inflateReset(&s.zs) != Z_OK) throw IoError(s.what + ": decompression failed");
      } else {
        s.ended = true;
      }
    } else if (rc == Z_BUF_ERROR) {
      if (s.zs.avail_in == 0 && s.consumed >= s.input.size()) return out.size() >= target;
      // otherwise no progress was possible only because output was full: loop again
    } else if (rc != Z_OK) {
      std::string reason = s.zs.msg ? s.zs.msg : "error " + std::to_string(rc);
      if (rc == Z_MEM_ERROR) throw IoError(s.what + ": not enough memory to decompress");
      throw IoError(s.what + ": compressed data is corrupt (" + reason + ")");
    }
  }
  return out.size() >= target;
}

// Stops at `expectedBytes` even when the stream holds more, as the readers want exactly the
// declared voxel data.
std::string inflateExactly(std::string_view compressed, std::uint64_t expectedBytes,
                           const std::string& what, const Progress::Range* progress) {
  Inflater inf(compressed, what);
  std::string out;
  if (!inf.inflateTo(out, expectedBytes, progress))
    throw IoError(what + ": compressed data ends after " + std::to_string(out.size()) + " of " +
                  std::to_string(expectedBytes) +
                  " bytes the header declares (file truncated or corrupt)");
  return out;
}

// Both forward to GzipStream's libdeflate encoders, so in-memory and streamed output are the
// same format (VirEn's 'VZ' members, which the fast reader recognises).
std::string gzipCompress(std::string_view data, int level) { return gzipMembers(data, level); }

std::string zlibCompress(std::string_view data, int level) { return zlibCompressFast(data, level); }

}  // namespace viren::io
