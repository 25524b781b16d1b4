// libFuzzer target: the nrrd reader on arbitrary bytes held in memory. Any input must end
// in a Volume or a viren::Error; crashes, leaks, hangs and huge allocations are bugs.
// Run: fuzz_nrrd -max_total_time=180 -rss_limit_mb=2048 -max_len=65536
//        -dict=tests/fuzz/nrrd.dict CORPUS_DIR tests/fuzz/corpus/nrrd
#include <cstddef>
#include <cstdint>
#include <string>

#include "viren/core/Error.h"
#include "viren/io/NrrdFormat.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const viren::Volume v = viren::io::NrrdReader::readFromBuffer(bytes, std::string());
    // Touch every voxel and the geometry so reads of uninitialised or short buffers show up.
    volatile double sink = v.range().first + v.geometry().indexToWorld({1, 2, 3})[0];
    (void)sink;
    // A geometry that passed the reader's checks is always valid.
    if (!v.geometry().validate().empty()) __builtin_trap();
  } catch (const viren::Error&) {
    // Expected for bad input.
  }
  return 0;
}
