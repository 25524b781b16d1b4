// Load benchmarks: a 512 x 512 x 400 int16 CT-like volume from NRRD (raw and gzip), a
// 512 x 512 x 200 uncompressed int16 DICOM series (one and several decoding threads), and the
// real JPEG-2000 series of ../shared/data when present.
//
// The input files are generated once and cached in /tmp/viren_bench ($VIREN_BENCH_DIR): about
// 200 MB of raw NRRD, a smaller gzip NRRD and 100 MB of DICOM (200 files of 512 KB).
// Reported: time per load (wall clock; the DICOM reader decodes on several threads), bytes per
// second of voxels delivered (SetBytesProcessed) and slices per second (SetItemsProcessed).

#include <benchmark/benchmark.h>
#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImageWriter.h>
#include <gdcmVR.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "DicomSeriesWriter.h"
#include "TestData.h"
#include "ZlibStream.h"
#include "viren/core/Progress.h"
#include "viren/core/Volume.h"
#include "viren/core/VolumeIO.h"
#include "viren/io/DicomSeriesReader.h"
#include "viren/io/NrrdFormat.h"

namespace fs = std::filesystem;
using viren::test::setDicomString;

namespace {

fs::path cacheDir() {
  if (const char* env = std::getenv("VIREN_BENCH_DIR")) return env;
  return "/tmp/viren_bench";
}

/// A CT-like slice in HU: air outside an elliptic body of soft tissue with noise, a spine-like
/// bright disc and a dark airway, so that compression behaves roughly like real CT.
void ctSlice(std::int16_t* out, int nx, int ny, int k, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 15.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i - nx / 2.0) / (nx * 0.42), y = (j - ny / 2.0) / (ny * 0.32);
      double hu = -1000.0;
      if (x * x + y * y < 1.0) {
        hu = 40.0;
        const double sx = (i - nx / 2.0), sy = (j - ny * 0.72);
        if (sx * sx + sy * sy < 900) hu = 700.0;
        const double ax = (i - nx / 2.0 - 10 * std::sin(k * 0.02)), ay = (j - ny * 0.4);
        if (ax * ax + ay * ay < 150) hu = -950.0;
      }
      out[j * nx + i] = static_cast<std::int16_t>(std::lround(hu + noise(rng)));
    }
}

constexpr int kNx = 512, kNy = 512, kNzNrrd = 400, kNzDicom = 200;

viren::Volume makeCt() {
  viren::ImageGeometry g;
  g.dimensions = {kNx, kNy, kNzNrrd};
  g.spacing = {0.78, 0.78, 1.0};
  g.origin = {-200, -200, -300};
  viren::Volume v(g, viren::ScalarType::Int16);
  std::mt19937 rng(42);
  auto* p = v.dataAs<std::int16_t>();
  for (int k = 0; k < kNzNrrd; ++k) ctSlice(p + std::size_t(k) * kNx * kNy, kNx, kNy, k, rng);
  return v;
}

/// The same CT as one zlib gzip member (level 6), as ITK, 3D Slicer and teem write it.
std::string ensureForeignGzipNrrd() {
  const fs::path file = cacheDir() / "ct_512x512x400_zlib6.nrrd";
  const fs::path done = fs::path(file.string() + ".complete");
  if (fs::exists(done) && fs::exists(file)) return file.string();
  std::cerr << "generating " << file << " (once)\n";
  const viren::Volume v = makeCt();
  const std::string out = viren::test::zlibDeflate(v.data(), v.byteSize(), true, 6);
  std::ofstream(file, std::ios::binary) << viren::io::NrrdWriter::header(v, true, "") << out;
  std::ofstream(done) << "ok\n";
  return file.string();
}

std::string ensureNrrd(bool gzip) {
  const fs::path dir = cacheDir();
  fs::create_directories(dir);
  // "members": VirEn's gzip since issue 10 (libdeflate, 1 MiB members); older caches were zlib.
  const fs::path file =
      dir / (std::string("ct_512x512x400_") + (gzip ? "gzip_members" : "raw") + ".nrrd");
  const fs::path done = fs::path(file.string() + ".complete");
  if (fs::exists(done) && fs::exists(file)) return file.string();
  std::cerr << "generating " << file << " (once)\n";
  viren::io::NrrdWriter(gzip).write(makeCt(), file.string(), viren::nullProgress().range());
  std::ofstream(done) << "ok\n";
  return file.string();
}

std::string ensureDicom() {
  const fs::path dir = cacheDir() / "dicom_512x512x200_uncompressed";
  const fs::path done = cacheDir() / "dicom_512x512x200_uncompressed.complete";
  if (fs::exists(done) && fs::is_directory(dir)) return dir.string();
  std::cerr << "generating " << dir << " (once)\n";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::mt19937 rng(43);
  std::vector<std::int16_t> hu(std::size_t(kNx) * kNy), stored(hu.size());
  viren::test::DicomSlice slice;  // axial, 0.78 x 0.78 x 1 mm, stored = HU + 1024
  slice.cols = kNx;
  slice.rows = kNy;
  slice.colSpacing = slice.rowSpacing = 0.78;
  slice.intercept = -1024;
  slice.pixels = {reinterpret_cast<const char*>(stored.data()), stored.size() * 2};
  for (int k = 0; k < kNzDicom; ++k) {
    ctSlice(hu.data(), kNx, kNy, k, rng);
    for (std::size_t q = 0; q < hu.size(); ++q) stored[q] = static_cast<std::int16_t>(hu[q] + 1024);
    slice.position = {-200.0, -200.0, -300.0 + 1.0 * k};
    gdcm::ImageWriter writer;
    viren::test::setDicomImage(writer.GetImage(), slice);
    gdcm::DataSet& ds = writer.GetFile().GetDataSet();
    setDicomString(ds, 0x0008, 0x0016, gdcm::VR::UI, viren::test::kCtImageStorage);
    setDicomString(ds, 0x0008, 0x0060, gdcm::VR::CS, "CT");
    setDicomString(ds, 0x0008, 0x103E, gdcm::VR::LO, "bench 512x512x200");
    setDicomString(ds, 0x0020, 0x000D, gdcm::VR::UI, "1.2.826.0.1.3680043.9.7777.2");
    setDicomString(ds, 0x0020, 0x000E, gdcm::VR::UI, "1.2.826.0.1.3680043.9.7777.2.1");
    setDicomString(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(k + 1));
    writer.SetFileName((dir / ("IM" + std::to_string(100000 + k))).string().c_str());
    if (!writer.Write()) {
      std::cerr << "cannot write the benchmark DICOM series in " << dir << "\n";
      std::exit(1);
    }
  }
  std::ofstream(done) << "ok\n";
  return dir.string();
}

/// What one load delivered (kept small: the volume itself is released every iteration).
struct Loaded {
  std::size_t bytes = 0;
  std::array<std::int64_t, 3> dims{0, 0, 0};
  std::string type;
  void take(const viren::Volume& v) {
    bytes = v.byteSize();
    dims = v.geometry().dimensions;
    type = viren::scalarTypeName(v.scalarType());
  }
};

void report(benchmark::State& state, const Loaded& l) {
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(l.bytes));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * l.dims[2]);
  state.counters["MB_per_load"] = static_cast<double>(l.bytes) / 1e6;
  state.SetLabel(std::to_string(l.dims[0]) + "x" + std::to_string(l.dims[1]) + "x" +
                 std::to_string(l.dims[2]) + " " + l.type);
}

/// Times one load of `path` per iteration and reports what the last one delivered.
void timeLoads(benchmark::State& state, const viren::VolumeReader& reader,
               const std::string& path) {
  Loaded last;
  for (auto _ : state) {
    viren::Volume v = reader.read(path, viren::nullProgress().range());
    benchmark::DoNotOptimize(v.data());
    last.take(v);
  }
  report(state, last);
}

/// Times loads of a DICOM folder; the argument is the number of decoding threads (0: the
/// reader's default).
void timeDicomLoads(benchmark::State& state, const std::string& dir) {
  viren::io::DicomSeriesReader reader;
  if (state.range(0) > 0) reader.setMaxThreads(static_cast<unsigned>(state.range(0)));
  state.counters["threads"] = reader.maxThreads();
  timeLoads(state, reader, dir);
}

void BM_LoadNrrd(benchmark::State& state, bool gzip) {
  timeLoads(state, viren::io::NrrdReader(), ensureNrrd(gzip));
}

void BM_LoadNrrdForeignGzip(benchmark::State& state) {
  timeLoads(state, viren::io::NrrdReader(), ensureForeignGzipNrrd());
}

/// Writing the CT as gzip NRRD (libdeflate members on both cores, through AtomicFile).
void BM_WriteNrrdGzip(benchmark::State& state) {
  const viren::Volume v = makeCt();
  const std::string out = (cacheDir() / "write_bench.nrrd").string();
  for (auto _ : state) viren::io::NrrdWriter(true).write(v, out, viren::nullProgress().range());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(v.byteSize()));
  state.counters["file_MB"] = static_cast<double>(fs::file_size(out)) / 1e6;
  fs::remove(out);
}

void BM_LoadDicomUncompressed(benchmark::State& state) { timeDicomLoads(state, ensureDicom()); }

void BM_LoadDicomJpeg2000Real(benchmark::State& state) {
  const auto dir = viren::test::sharedData("dicom_jpeg2000_series");
  if (dir.empty()) {
    state.SkipWithError("../shared/data/dicom_jpeg2000_series not found");
    return;
  }
  timeDicomLoads(state, dir.string());
}

}  // namespace

BENCHMARK_CAPTURE(BM_LoadNrrd, raw_512x512x400_int16, false)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_LoadNrrd, gzip_512x512x400_int16, true)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_LoadNrrdForeignGzip)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteNrrdGzip)->Unit(benchmark::kMillisecond)->UseRealTime();
// Argument: decoding threads (0 = the reader's default: hardware concurrency, at most 4).
BENCHMARK(BM_LoadDicomUncompressed)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadDicomJpeg2000Real)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
