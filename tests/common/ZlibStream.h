#pragma once
// One zlib deflate stream (a gzip member or a zlib stream) as other tools write them (ITK,
// 3D Slicer, teem, MetaIO): the foreign-file cases of the gzip tests and benchmarks.
#include <zlib.h>

#include <string>

namespace viren::test {

inline std::string zlibDeflate(const void* data, std::size_t size, bool gzip, int level = 6) {
  z_stream zs{};
  deflateInit2(&zs, level, Z_DEFLATED, gzip ? 15 + 16 : 15, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&zs, size) + 64, '\0');
  zs.next_in = static_cast<Bytef*>(const_cast<void*>(data));
  zs.avail_in = static_cast<uInt>(size);
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

inline std::string zlibDeflate(const std::string& data, bool gzip, int level = 6) {
  return zlibDeflate(data.data(), data.size(), gzip, level);
}

}  // namespace viren::test
