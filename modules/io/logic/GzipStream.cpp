#include "viren/io/GzipStream.h"

#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include "viren/core/Error.h"
#include "viren/io/HeaderText.h"

namespace viren::io {

namespace {

// Buffer sizes bound the memory of a read: a VirEn member (1 MiB of input, compressed) fits the
// input buffer several times over, so a batch of them can be decoded from one fill.
constexpr std::size_t kInputBuffer = 4u << 20;     // compressed bytes held at once
constexpr std::size_t kMaxFastMember = 16u << 20;  // larger 'VZ' members go through zlib
constexpr std::size_t kMemberHeader = 20;          // gzip header with our extra field
constexpr std::size_t kMaxBatch = 16;              // members decoded per batch

// gzip stores its sizes and CRC little-endian (RFC 1952), whatever the host.
std::uint32_t le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

void putLe32(unsigned char* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}

/// Size of a VirEn member starting at `p` ('VZ' extra subfield), or 0 when it is another kind
/// of gzip member (or not enough bytes are there to tell).
/// Walks the FEXTRA subfields of a gzip header (RFC 1952 2.3.1.1: ID1 ID2, LEN, data). Any
/// length that runs past the extra field makes the member "not ours" (0), so a crafted header
/// can only ever send a member to zlib, never make us read out of bounds.
std::size_t virenMemberSize(const unsigned char* p, std::size_t avail) {
  if (avail < 12 || p[0] != 0x1f || p[1] != 0x8b || p[2] != 8 || !(p[3] & 4)) return 0;
  const std::size_t xlen = p[10] | static_cast<std::size_t>(p[11]) << 8;
  if (avail < 12 + xlen) return 0;
  for (std::size_t i = 12; i + 4 <= 12 + xlen;) {
    const std::size_t len = p[i + 2] | static_cast<std::size_t>(p[i + 3]) << 8;
    if (i + 4 + len > 12 + xlen) return 0;
    if (p[i] == 'V' && p[i + 1] == 'Z' && len == 4) return le32(p + i + 4);
    i += 4 + len;
  }
  return 0;
}

}  // namespace

// The +64 allows for gzip header and trailer bytes, which hold no data: without it a tiny but
// valid stream (a few bytes of zeros) could be refused.
void checkCompressedSize(std::uint64_t compressedBytes, std::uint64_t declaredBytes,
                         const std::string& what) {
  if (declaredBytes / kMaxDeflateRatio > compressedBytes + 64)
    throw IoError(what + ": the header declares " + humanBytes(static_cast<double>(declaredBytes)) +
                  " of data, but " + humanBytes(static_cast<double>(compressedBytes)) +
                  " of compressed data cannot hold that much (file truncated or crafted)");
}

// Linux only (/proc/meminfo, values in kB). Where it cannot be read the check passes and the
// allocation itself decides (bad_alloc becomes IoError in guardReader). MemAvailable is what
// the kernel can hand out without swapping; free swap counts too, so only a request that
// cannot be met at all is refused.
void checkMemoryFor(std::uint64_t bytes, const std::string& what) {
  std::ifstream mi("/proc/meminfo");
  std::string key;
  std::uint64_t value = 0, avail = 0, swap = 0;
  bool known = false;
  std::string unit;
  while (mi >> key >> value >> unit) {
    if (key == "MemAvailable:") {
      avail = value * 1024;
      known = true;
    } else if (key == "SwapFree:") {
      swap = value * 1024;
    }
  }
  if (known && bytes > avail + swap)
    throw IoError(what + " needs " + humanBytes(static_cast<double>(bytes)) +
                  " of memory; this computer has " + humanBytes(static_cast<double>(avail + swap)) +
                  " available");
}

// ---------------------------------------------------------------------------------------------
// InflateStream
// ---------------------------------------------------------------------------------------------

// Decoder state. `mode`: Boundary = between members, where the next one's kind decides the
// decoder; Zlib = inside a stream zlib is inflating; Ended = no more data. `first` is true
// until a member has been decoded: junk before the first member is an error, junk after the
// last ends the data (as gzip -d does with trailing garbage).
struct InflateStream::State {
  const ByteSource& src;
  std::uint64_t begin, end, pos;
  std::string what;
  std::vector<unsigned char> in;
  std::size_t inStart = 0, inEnd = 0;
  enum class Mode { Boundary, Zlib, Ended } mode = Mode::Boundary;
  bool first = true;
  z_stream zs{};
  bool zInit = false;
  libdeflate_decompressor* ld[2] = {nullptr, nullptr};
  std::vector<unsigned char> pending;  // decoded bytes of a member not yet handed out
  std::size_t pendingPos = 0;
  std::uint64_t fast = 0;
  std::size_t peak = 0;

  State(const ByteSource& s, std::uint64_t off, std::uint64_t len, std::string w)
      : src(s), begin(off), end(off + len), pos(off), what(std::move(w)) {}
  ~State() {
    if (zInit) inflateEnd(&zs);
    for (auto* d : ld)
      if (d) libdeflate_free_decompressor(d);
  }

  std::size_t avail() const { return inEnd - inStart; }

  /// Makes at least `want` bytes available when the source has them; returns avail().
  /// Compacts the unread bytes to the front before reading more, so the buffer grows only when a
  /// single member is larger than it (kMaxFastMember caps that).
  std::size_t refill(std::size_t want) {
    if (avail() >= want || pos >= end) return avail();
    if (inStart > 0) {
      std::memmove(in.data(), in.data() + inStart, avail());
      inEnd -= inStart;
      inStart = 0;
    }
    if (in.size() < std::max(want, kInputBuffer)) in.resize(std::max(want, kInputBuffer));
    peak = std::max(peak, in.size());
    const std::size_t room = in.size() - inEnd;
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(room, end - pos));
    src.read(pos, in.data() + inEnd, n);
    pos += n;
    inEnd += n;
    return avail();
  }

  // One decompressor per decoding thread: libdeflate's objects are not thread-safe, and they are
  // allocated lazily because files of other writers never need them.
  libdeflate_decompressor* decompressor(int i) {
    if (!ld[i]) ld[i] = libdeflate_alloc_decompressor();
    if (!ld[i]) throw IoError(what + ": not enough memory to decompress");
    return ld[i];
  }

  // windowBits 15 + 32: zlib detects the gzip or zlib wrapper itself, so MetaImage's zlib data
  // and a .nii.gz share one path. inflateReset2 reuses the state for the next member.
  void startZlib() {
    const int rc = zInit ? inflateReset2(&zs, 15 + 32) : inflateInit2(&zs, 15 + 32);
    if (rc != Z_OK) throw IoError(what + ": cannot initialise decompression");
    zInit = true;
    mode = Mode::Zlib;
  }

  [[noreturn]] void corrupt(const std::string& why) {
    throw IoError(what + ": compressed data is corrupt (" + why + ")");
  }

  // Progress in compressed bytes consumed: the only measure known before inflating. Cancel is
  // checked here, between decoding steps.
  void progressAt(const Progress::Range* progress) const {
    if (!progress) return;
    progress->throwIfCanceled();
    const std::uint64_t done = pos - begin - avail();
    if (end > begin)
      progress->setFraction(static_cast<double>(done) / static_cast<double>(end - begin));
  }

  /// Decodes VirEn members that lie wholly in the buffer and in `dst` (two threads). Returns
  /// the bytes produced; 0 when the next member is not one of ours or does not fit.
  std::uint64_t fastBatch(unsigned char* dst, std::uint64_t room) {
    struct Job {
      std::size_t inOff, size, outOff, isize;
      libdeflate_result rc = LIBDEFLATE_SUCCESS;
      std::size_t actual = 0;
    };
    // Collects consecutive VirEn members that are whole in the input buffer and whose ISIZE fits
    // in the caller's room; each gets its own output slice, so the threads never share memory.
    std::vector<Job> jobs;
    std::size_t off = inStart;
    std::uint64_t out = 0;
    while (jobs.size() < kMaxBatch) {
      const std::size_t s = virenMemberSize(in.data() + off, inEnd - off);
      if (s < kMemberHeader + 8 || s > kMaxFastMember || s > inEnd - off) break;
      const std::size_t isize = le32(in.data() + off + s - 4);
      if (isize > room - out || isize > kMaxFastMember) break;
      jobs.push_back({off, s, static_cast<std::size_t>(out), isize});
      off += s;
      out += isize;
    }
    if (jobs.empty()) return 0;
    // Thread t decodes members t, t + 2, ...: even and odd members on two threads (the machines
    // VirEn targets have two cores). actualIn must equal the member size, else trailing bytes
    // inside a member would go unnoticed.
    auto run = [&](int t) {
      libdeflate_decompressor* d = ld[t];
      for (std::size_t i = static_cast<std::size_t>(t); i < jobs.size(); i += 2) {
        Job& j = jobs[i];
        std::size_t actualIn = 0;
        j.rc = libdeflate_gzip_decompress_ex(d, in.data() + j.inOff, j.size, dst + j.outOff,
                                             j.isize, &actualIn, &j.actual);
        if (j.rc == LIBDEFLATE_SUCCESS && actualIn != j.size) j.rc = LIBDEFLATE_BAD_DATA;
      }
    };
    decompressor(0);
    if (jobs.size() > 1) {
      decompressor(1);
      std::thread second(run, 1);
      run(0);
      second.join();
    } else {
      run(0);
    }
    // Errors are checked after join(): throwing from the worker thread would terminate.
    for (const Job& j : jobs)
      if (j.rc != LIBDEFLATE_SUCCESS || j.actual != j.isize)
        corrupt(j.rc == LIBDEFLATE_SUCCESS ? "member size mismatch" : "bad deflate member");
    inStart = off;
    fast += jobs.size();
    first = false;
    return out;
  }

  /// Decodes one VirEn member that does not fit in the caller's room into `pending`.
  /// Used when the caller's room is smaller than the next member (small reads such as a header):
  /// the member is decoded whole and handed out piecewise from `pending`.
  bool fastIntoPending() {
    const std::size_t s = virenMemberSize(in.data() + inStart, avail());
    if (s < kMemberHeader + 8 || s > kMaxFastMember || s > avail()) return false;
    const std::size_t isize = le32(in.data() + inStart + s - 4);
    if (isize > kMaxFastMember) return false;
    pending.resize(isize);
    pendingPos = 0;
    std::size_t actualIn = 0, actualOut = 0;
    const auto rc = libdeflate_gzip_decompress_ex(decompressor(0), in.data() + inStart, s,
                                                  pending.data(), isize, &actualIn, &actualOut);
    if (rc != LIBDEFLATE_SUCCESS || actualIn != s || actualOut != isize)
      corrupt("bad deflate member");
    inStart += s;
    ++fast;
    first = false;
    return true;
  }
};

// The length is clipped to the source so that a header's declared size can never make the
// stream read past the end of the file.
InflateStream::InflateStream(const ByteSource& src, std::uint64_t offset, std::uint64_t length,
                             std::string what)
    : s_(std::make_unique<State>(src, offset,
                                 std::min(length, src.size() - std::min(offset, src.size())),
                                 std::move(what))) {}

InflateStream::~InflateStream() = default;

std::uint64_t InflateStream::fastMembers() const { return s_->fast; }
std::size_t InflateStream::peakBufferBytes() const { return s_->peak; }

// Produces up to n bytes from, in order: a member decoded earlier into `pending`, a batch of
// VirEn members (libdeflate, two threads), or zlib's streaming inflate for everything else.
std::uint64_t InflateStream::read(void* dstVoid, std::uint64_t n, const Progress::Range* progress) {
  State& s = *s_;
  auto* dst = static_cast<unsigned char*>(dstVoid);
  std::uint64_t produced = 0;
  while (produced < n) {
    if (s.pendingPos < s.pending.size()) {
      const std::size_t k = static_cast<std::size_t>(
          std::min<std::uint64_t>(n - produced, s.pending.size() - s.pendingPos));
      std::memcpy(dst + produced, s.pending.data() + s.pendingPos, k);
      s.pendingPos += k;
      produced += k;
      if (s.pendingPos == s.pending.size()) {
        s.pending.clear();
        // Release the member buffer: a volume read must not keep up to 16 MB of it alive.
        s.pending.shrink_to_fit();
        s.pendingPos = 0;
      }
      continue;
    }
    s.progressAt(progress);
    if (s.mode == State::Mode::Ended) break;
    if (s.mode == State::Mode::Boundary) {
      s.refill(kInputBuffer);
      if (s.avail() == 0) {
        s.mode = State::Mode::Ended;
        break;
      }
      const unsigned char* p = s.in.data() + s.inStart;
      const bool gzipMagic = s.avail() >= 2 && p[0] == 0x1f && p[1] == 0x8b;
      if (!gzipMagic && !s.first) {  // anything after the last member ends the data
        s.mode = State::Mode::Ended;
        break;
      }
      if (gzipMagic) {
        // A member of VirEn's carries its size: decoded and checked whole by libdeflate. One
        // whose size field or ISIZE cannot be right is corrupt (it must not fall back to zlib,
        // which checks the CRC only at a trailer it may never reach).
        const std::size_t member = virenMemberSize(p, s.avail());
        if (member != 0) {
          if (member < kMemberHeader + 8 || member > kMaxFastMember)
            s.corrupt("a member's size field is wrong");
          if (s.refill(member) < member)
            throw IoError(s.what + ": the file is truncated (its last compressed member ends " +
                          std::to_string(member - s.avail()) + " bytes past the end)");
          if (le32(s.in.data() + s.inStart + member - 4) > kMaxFastMember)
            s.corrupt("a member's size field is wrong");
          if (const std::uint64_t got = s.fastBatch(dst + produced, n - produced)) {
            produced += got;
            continue;
          }
          if (!s.fastIntoPending()) s.corrupt("a member cannot be decoded");
          continue;
        }
      }
      s.startZlib();
    }
    // zlib streaming straight into the caller's memory
    if (s.avail() == 0 && s.refill(kInputBuffer) == 0) break;  // data ends inside a stream
    s.zs.next_in = s.in.data() + s.inStart;
    s.zs.avail_in = static_cast<uInt>(s.avail());
    // zlib's avail_out is a 32-bit uInt: feed it at most 1 GB per call.
    const std::size_t room =
        static_cast<std::size_t>(std::min<std::uint64_t>(n - produced, 1u << 30));
    s.zs.next_out = dst + produced;
    s.zs.avail_out = static_cast<uInt>(room);
    const int rc = inflate(&s.zs, Z_NO_FLUSH);
    s.inStart += s.avail() - s.zs.avail_in;
    produced += room - s.zs.avail_out;
    if (rc == Z_STREAM_END) {
      s.mode = State::Mode::Boundary;
      s.first = false;
    } else if (rc == Z_MEM_ERROR) {
      throw IoError(s.what + ": not enough memory to decompress");
    } else if (rc != Z_OK && rc != Z_BUF_ERROR) {
      // Z_BUF_ERROR is not an error: no progress was possible this call, and the loop refills.
      s.corrupt(s.zs.msg ? s.zs.msg : "error " + std::to_string(rc));
    }
  }
  s.progressAt(progress);
  return produced;
}

// Skipped bytes still have to be inflated; a scratch buffer of at most 1 MB bounds the memory
// whatever `n` a header asks for.
std::uint64_t InflateStream::skip(std::uint64_t n, const Progress::Range* progress) {
  std::vector<unsigned char> scratch(
      static_cast<std::size_t>(std::min<std::uint64_t>(n, 1u << 20)));
  std::uint64_t done = 0;
  while (done < n) {
    const std::uint64_t k =
        read(scratch.data(), std::min<std::uint64_t>(n - done, scratch.size()), progress);
    if (k == 0) break;
    done += k;
  }
  return done;
}

void InflateStream::readExactly(void* dst, std::uint64_t n, const Progress::Range* progress) {
  const std::uint64_t got = read(dst, n, progress);
  if (got < n)
    throw IoError(s_->what + ": compressed data ends after " + std::to_string(got) + " of " +
                  std::to_string(n) + " bytes the header declares (file truncated or corrupt)");
}

// Called after the last voxel so that a corrupt stream is reported instead of showing a
// volume whose tail is silently wrong.
void InflateStream::checkTrailer() {
  State& s = *s_;
  if (s.mode != State::Mode::Zlib) return;  // libdeflate members were checked whole
  // zlib checks a member's CRC (or a zlib stream's Adler-32) only when it reads the trailer:
  // inflate what follows the last byte asked for (data beyond what the header declares is
  // dropped, at most kMaxCompressedSkipBytes of it) up to the end of the stream.
  std::vector<unsigned char> scratch(64 << 10);
  std::uint64_t extra = 0;
  while (extra <= kMaxCompressedSkipBytes) {
    if (s.avail() == 0 && s.refill(kInputBuffer) == 0)
      throw IoError(s.what +
                    ": the compressed data ends before its end-of-stream check "
                    "(file truncated)");
    s.zs.next_in = s.in.data() + s.inStart;
    s.zs.avail_in = static_cast<uInt>(s.avail());
    s.zs.next_out = scratch.data();
    s.zs.avail_out = static_cast<uInt>(scratch.size());
    const int rc = inflate(&s.zs, Z_NO_FLUSH);
    s.inStart += s.avail() - s.zs.avail_in;
    extra += scratch.size() - s.zs.avail_out;
    if (rc == Z_STREAM_END) {
      s.mode = State::Mode::Boundary;
      return;
    }
    if (rc == Z_MEM_ERROR) throw IoError(s.what + ": not enough memory to decompress");
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      s.corrupt(s.zs.msg ? s.zs.msg : "error " + std::to_string(rc));
  }
  throw IoError(s.what + ": the compressed data holds more than " +
                humanBytes(static_cast<double>(kMaxCompressedSkipBytes)) +
                " beyond what the header declares (corrupt or crafted)");
}

namespace {

/// Inflates and drops the `skip` bytes before the voxels (at most kMaxCompressedSkipBytes).
/// The limit guards against a header whose byte skip would inflate gigabytes only to drop them
/// (a gzip bomb in the skip rather than in the voxels).
void skipToVoxels(InflateStream& z, std::uint64_t skip, const std::string& what) {
  if (skip > kMaxCompressedSkipBytes)
    throw IoError(what + ": the header asks to skip " + humanBytes(static_cast<double>(skip)) +
                  " of decompressed data before the voxels (at most " +
                  humanBytes(static_cast<double>(kMaxCompressedSkipBytes)) +
                  " is accepted: crafted or corrupt header)");
  if (skip > 0 && z.skip(skip, nullptr) < skip)
    throw IoError(what + ": compressed data ends before the " + std::to_string(skip) +
                  " bytes the header says to skip (file truncated or corrupt)");
}

}  // namespace

// The ratio check runs before the stream is created: a declared size the compressed bytes
// cannot possibly hold is refused without inflating anything.
Volume readCompressedVolume(const ByteSource& src, std::uint64_t offset, std::uint64_t length,
                            std::uint64_t skip, const ImageGeometry& g, StoredType stored,
                            bool bigEndian, double slope, double intercept,
                            const Progress::Range& progress, const std::string& what) {
  const std::uint64_t total = static_cast<std::uint64_t>(g.voxelCount()) *
                              static_cast<std::uint64_t>(storedTypeSize(stored));
  const std::uint64_t avail = offset < src.size() ? std::min(length, src.size() - offset) : 0;
  if (skip <= kMaxCompressedSkipBytes) checkCompressedSize(avail, skip + total, what);
  auto z = std::make_unique<InflateStream>(src, offset, avail, what);
  if (storedIsVolumeType(stored, slope, intercept))
    return readCompressedVolume(*z, skip, g, stored, bigEndian, slope, intercept, progress, what);
  // A conversion: inflated through a fixed buffer, twice when the type depends on the range
  // (rescaled integers), so that memory stays at the converted volume plus the buffer.
  // restart() re-creates the stream from the file offset: a DEFLATE stream cannot seek, so the
  // second pass of convertVolume inflates the data again instead of keeping a copy.
  struct Stream : VoxelStream {
    const ByteSource& src;
    std::uint64_t offset, avail, skip;
    std::string what;
    std::unique_ptr<InflateStream> z;
    Stream(const ByteSource& s, std::uint64_t o, std::uint64_t a, std::uint64_t k, std::string w,
           std::unique_ptr<InflateStream> first)
        : src(s), offset(o), avail(a), skip(k), what(std::move(w)), z(std::move(first)) {}
    void start() { skipToVoxels(*z, skip, what); }
    void read(void* dst, std::size_t n) override { z->readExactly(dst, n); }
    void restart() override {
      z.reset();  // the first stream's buffers go before the second's come
      z = std::make_unique<InflateStream>(src, offset, avail, what);
      start();
    }
  } in(src, offset, avail, skip, what, std::move(z));
  in.start();
  Volume v = convertVolume(in, g, stored, bigEndian, slope, intercept, progress);
  in.z->checkTrailer();
  return v;
}

// The single-pass variant for a stream the caller already started (NIfTI, whose header is
// inflated from the same stream).
Volume readCompressedVolume(InflateStream& z, std::uint64_t skip, const ImageGeometry& g,
                            StoredType stored, bool bigEndian, double slope, double intercept,
                            const Progress::Range& progress, const std::string& what) {
  const std::uint64_t n = static_cast<std::uint64_t>(g.voxelCount());
  const std::uint64_t total = n * static_cast<std::uint64_t>(storedTypeSize(stored));
  skipToVoxels(z, skip, what);
  if (storedIsVolumeType(stored, slope, intercept)) {
    const auto same = toScalarIfExact(stored);
    checkMemoryFor(total, what);
    // Defensive: storage that did not come out at the requested size is refused with a message
    // rather than written into.
    Volume v(g, *same);
    if (v.byteSize() != total)
      throw IoError("not enough memory for a volume of " + humanBytes(static_cast<double>(total)));
    z.readExactly(v.data(), total, &progress);
    z.checkTrailer();
    // Swapped in place after the read: the file's byte order differs from the host's.
    if (bigEndian == hostIsLittleEndian()) swapBytes(v.data(), n, storedTypeSize(stored));
    // The voxels were written behind the Volume's back: its cached value range is stale.
    v.invalidateRange();
    return v;
  }
  // A conversion: the stored bytes are held once and converted by makeVolume, so this path
  // peaks at stored plus converted size.
  checkMemoryFor(total, what);
  std::string bytes(static_cast<std::size_t>(total), '\0');
  z.readExactly(bytes.data(), total, &progress);
  z.checkTrailer();
  return makeVolume(g, stored, bigEndian, bytes, slope, intercept);
}

// ---------------------------------------------------------------------------------------------
// Compression
// ---------------------------------------------------------------------------------------------

namespace {

// Owns a libdeflate compressor (RAII): flushBatch creates one per thread, and an exception
// must not leak it.
struct Compressor {
  libdeflate_compressor* c = nullptr;
  explicit Compressor(int level) : c(libdeflate_alloc_compressor(level)) {
    if (!c) throw IoError("cannot initialise compression (level " + std::to_string(level) + ")");
  }
  ~Compressor() { libdeflate_free_compressor(c); }
};

/// One gzip member holding `data`, with its total size in the 'VZ' extra subfield.
/// Header bytes: ID1 ID2, CM 8 (deflate), FLG FEXTRA, MTIME 0, XFL 0, OS 3 (Unix), XLEN 8, then
/// subfield 'V','Z' of 4 bytes holding the size of the whole member, filled in once the
/// deflated size is known. Other readers ignore the unknown subfield (RFC 1952).
std::string compressMember(libdeflate_compressor* c, std::string_view data) {
  const std::size_t bound = libdeflate_deflate_compress_bound(c, data.size());
  std::string out(kMemberHeader + bound + 8, '\0');
  auto* p = reinterpret_cast<unsigned char*>(out.data());
  const unsigned char head[16] = {0x1f, 0x8b, 8, 4, 0, 0, 0, 0, 0, 3, 8, 0, 'V', 'Z', 4, 0};
  std::memcpy(p, head, sizeof head);
  const std::size_t deflated =
      libdeflate_deflate_compress(c, data.data(), data.size(), p + kMemberHeader, bound);
  if (deflated == 0) throw IoError("compression failed");
  const std::size_t total = kMemberHeader + deflated + 8;
  putLe32(p + 16, static_cast<std::uint32_t>(total));
  putLe32(p + kMemberHeader + deflated, libdeflate_crc32(0, data.data(), data.size()));
  putLe32(p + kMemberHeader + deflated + 4, static_cast<std::uint32_t>(data.size()));
  out.resize(total);
  return out;
}

}  // namespace

// Blocks below 4 KB would make the per-member header and trailer a significant overhead.
GzipMemberWriter::GzipMemberWriter(AtomicFile& out, int level, std::size_t blockBytes)
    : out_(out), level_(level), blockBytes_(std::max<std::size_t>(blockBytes, 4096)) {}

GzipMemberWriter::~GzipMemberWriter() = default;

// Full blocks are queued and compressed in batches of 2 * kMaxBatch, so at most about 32 MB of
// input waits in memory whatever the volume size.
void GzipMemberWriter::write(const void* data, std::size_t n, const Progress::Range* progress) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    if (current_.capacity() < blockBytes_) current_.reserve(blockBytes_);
    const std::size_t k = std::min(n, blockBytes_ - current_.size());
    current_.append(p, k);
    p += k;
    n -= k;
    if (current_.size() == blockBytes_) {
      pending_.push_back(std::move(current_));
      current_.clear();
      if (pending_.size() >= 2 * kMaxBatch) flushBatch(progress);
    }
  }
}

// An empty stream still gets one (empty) member: a file of zero bytes is not valid gzip.
void GzipMemberWriter::finish(const Progress::Range* progress) {
  if (!current_.empty() || (pending_.empty() && compressed_ == 0)) {
    pending_.push_back(std::move(current_));
    current_.clear();
  }
  flushBatch(progress);
}

// Members are compressed on two threads (t = 0 and 1, alternating blocks) but written in their
// original order, so the output is the same as a sequential compression.
void GzipMemberWriter::flushBatch(const Progress::Range* progress) {
  if (pending_.empty()) return;
  if (progress) progress->throwIfCanceled();
  std::vector<std::string> done(pending_.size());
  std::exception_ptr error;
  std::mutex errorMutex;  // both threads may fail (out of memory): the first error is kept
  auto run = [&](std::size_t t) {
    try {
      Compressor c(level_);
      for (std::size_t i = t; i < pending_.size(); i += 2)
        done[i] = compressMember(c.c, pending_[i]);
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error) error = std::current_exception();
    }
  };
  if (pending_.size() > 1) {
    std::thread second(run, 1);
    run(0);
    second.join();
  } else {
    run(0);
  }
  // An exception cannot cross a thread: it is captured in the worker and rethrown here, after
  // join(), on the calling thread.
  if (error) std::rethrow_exception(error);
  for (const std::string& m : done) {
    out_.write(m);
    compressed_ += m.size();
  }
  pending_.clear();
}

// Written in 16 MB chunks; on a big-endian host each chunk is swapped in a copy, never in the
// (const) volume. Progress stops at 95 %: the writers set 1.0 only after their commit (sync
// and rename), which can take a while on slow disks.
void writeVoxelsLittleEndian(const Volume& v, AtomicFile& out, bool gzip,
                             const Progress::Range& progress, GzipMemberWriter* gz) {
  std::unique_ptr<GzipMemberWriter> own;
  if (gzip && !gz) {
    own = std::make_unique<GzipMemberWriter>(out);
    gz = own.get();
  }
  const auto* p = static_cast<const char*>(v.data());
  const std::size_t total = v.byteSize();
  const int size = scalarTypeSize(v.scalarType());
  constexpr std::size_t kChunk = 16u << 20;
  std::string swapped;
  for (std::size_t pos = 0; pos < total;) {
    progress.throwIfCanceled();
    const std::size_t k = std::min(kChunk, total - pos);
    const char* chunk = p + pos;
    if (!hostIsLittleEndian()) {
      swapped.assign(chunk, k);
      swapBytes(swapped.data(), k / size, size);
      chunk = swapped.data();
    }
    if (gz) {
      gz->write(chunk, k, &progress);
    } else {
      out.write(chunk, k);
    }
    pos += k;
    progress.setFraction(0.95 * static_cast<double>(pos) / static_cast<double>(total));
  }
  if (gz) gz->finish(&progress);
}

// The same 1 MiB 'VZ' members as GzipMemberWriter, in one thread, for data already in memory.
std::string gzipMembers(std::string_view data, int level) {
  Compressor c(level);
  std::string out;
  constexpr std::size_t kBlock = 1u << 20;
  for (std::size_t pos = 0; pos < data.size() || (pos == 0 && out.empty()); pos += kBlock) {
    out += compressMember(c.c, data.substr(pos, kBlock));
    if (data.empty()) break;
  }
  return out;
}

std::string zlibCompressFast(std::string_view data, int level) {
  Compressor c(level);
  const std::size_t bound = libdeflate_zlib_compress_bound(c.c, data.size());
  std::string out(bound, '\0');
  const std::size_t n = libdeflate_zlib_compress(c.c, data.data(), data.size(), out.data(), bound);
  if (n == 0) throw IoError("compression failed");
  out.resize(n);
  return out;
}

}  // namespace viren::io
