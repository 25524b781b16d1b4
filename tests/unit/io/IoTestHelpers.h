#pragma once
// Helpers shared by the I/O tests: test volumes of every scalar type with anisotropic, oblique
// and mirrored geometry, comparisons of voxels and world geometry, file bytes, and the messages
// of the errors a read throws.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "viren/core/Error.h"
#include "viren/core/ImageGeometry.h"
#include "viren/core/Volume.h"

namespace viren::test {

inline std::vector<ScalarType> allScalarTypes() {
  return {ScalarType::UInt8,  ScalarType::Int8,  ScalarType::UInt16,  ScalarType::Int16,
          ScalarType::UInt32, ScalarType::Int32, ScalarType::Float32, ScalarType::Float64};
}

/// CT-typical anisotropic voxels, axis-aligned.
inline ImageGeometry anisotropicGeometry() {
  ImageGeometry g;
  g.dimensions = {7, 5, 4};
  g.spacing = {0.7, 0.7, 1.25};
  g.origin = {-120.5, 33.25, -402.75};
  return g;
}

/// Rotation of 30 degrees about z with the x axis flipped (det -1), anisotropic spacing.
inline ImageGeometry obliqueMirroredGeometry() {
  ImageGeometry g = anisotropicGeometry();
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  // Columns: axis 0 = -(c, s, 0), axis 1 = (-s, c, 0), axis 2 = (0, 0, 1).
  g.direction = {-c, -s, 0, -s, c, 0, 0, 0, 1};
  return g;
}

/// An oblique rotation about a tilted axis (all direction entries non-zero).
inline ImageGeometry obliqueGeometry() {
  ImageGeometry g = anisotropicGeometry();
  const double ax = 0.3, ay = -0.5, az = 0.8;  // rotation vector
  const double th = std::sqrt(ax * ax + ay * ay + az * az);
  const double x = ax / th, y = ay / th, z = az / th, c = std::cos(th), s = std::sin(th), t = 1 - c;
  g.direction = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
                 t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
                 t * x * z - s * y, t * y * z + s * x, t * z * z + c};
  return g;
}

/// The geometries every round trip goes through: anisotropic, oblique and mirrored, oblique.
inline std::vector<ImageGeometry> roundTripGeometries() {
  return {anisotropicGeometry(), obliqueMirroredGeometry(), obliqueGeometry()};
}

/// Voxels 0..7 of a 2x2x2 uint8 volume, for hand-written headers.
inline const std::string kVoxels8("\x00\x01\x02\x03\x04\x05\x06\x07", 8);

/// Deterministic values covering the type's sign and, for floats, fractions.
inline double patternValue(ScalarType t, std::int64_t n) {
  switch (t) {
    case ScalarType::UInt8:
      return static_cast<double>((n * 37) % 256);
    case ScalarType::Int8:
      return static_cast<double>((n * 37) % 256 - 128);
    case ScalarType::UInt16:
      return static_cast<double>((n * 997) % 65536);
    case ScalarType::Int16:
      return static_cast<double>((n * 997) % 65536 - 32768);
    case ScalarType::UInt32:
      return static_cast<double>((n * 104729LL * 1013) % 4294967296LL);
    case ScalarType::Int32:
      return static_cast<double>((n * 104729LL * 1013) % 4294967296LL - 2147483648LL);
    case ScalarType::Float32:
      return ((n * 37) % 2000 - 1000) * 0.25;
    case ScalarType::Float64:
      return ((n * 37) % 2000 - 1000) * 0.1 + 1e-9 * n;
  }
  return 0;
}

inline Volume makePatternVolume(const ImageGeometry& g, ScalarType t) {
  Volume v(g, t);
  const std::int64_t n = g.voxelCount();
  dispatchScalar(t, v.data(), [&](auto* p) {
    using T = std::remove_pointer_t<decltype(p)>;
    for (std::int64_t i = 0; i < n; ++i) p[i] = static_cast<T>(patternValue(t, i));
  });
  v.invalidateRange();
  return v;
}

inline void expectSameVoxels(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.scalarType(), b.scalarType());
  ASSERT_EQ(a.geometry().dimensions, b.geometry().dimensions);
  ASSERT_EQ(a.byteSize(), b.byteSize());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.byteSize())) << "voxel data differ";
}

/// Geometry within tolerance, and world positions of known voxels within `mm`.
inline void expectSameGeometry(const ImageGeometry& expected, const ImageGeometry& actual,
                               double tol, double mm) {
  EXPECT_TRUE(expected.approxEquals(actual, tol))
      << "origin " << actual.origin[0] << " " << actual.origin[1] << " " << actual.origin[2]
      << " spacing " << actual.spacing[0] << " " << actual.spacing[1] << " " << actual.spacing[2];
  const auto& d = expected.dimensions;
  for (const Vec3 idx :
       {Vec3{0, 0, 0}, Vec3{1, 2, 3}, Vec3{double(d[0] - 1), double(d[1] - 1), double(d[2] - 1)}}) {
    const Vec3 we = expected.indexToWorld(idx), wa = actual.indexToWorld(idx);
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(we[r], wa[r], mm)
          << "world of voxel (" << idx[0] << "," << idx[1] << "," << idx[2] << ") axis " << r;
  }
}

inline void expectWorld(const ImageGeometry& g, const Vec3& index, const Vec3& expected,
                        double mm = 1e-4) {
  const Vec3 w = g.indexToWorld(index);
  for (int r = 0; r < 3; ++r)
    EXPECT_NEAR(w[r], expected[r], mm)
        << "world of (" << index[0] << "," << index[1] << "," << index[2] << ") axis " << r;
}

inline std::string readAll(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline void writeAll(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Random bytes (fixed seed).
inline std::string randomBytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (auto& c : s) c = static_cast<char>(rng() & 0xff);
  return s;
}

/// Big-endian bytes of 16-bit values.
inline std::string bigEndian16(const std::vector<std::int16_t>& values) {
  std::string s;
  for (auto v : values) {
    const auto u = static_cast<std::uint16_t>(v);
    s += static_cast<char>(u >> 8);
    s += static_cast<char>(u & 0xff);
  }
  return s;
}

/// The message of the IoError that f throws; "<wrong exception type> ..." for another exception,
/// "<no error>" when nothing is thrown (for tests that look for words in the message).
template <typename F>
std::string errorMessageOf(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<wrong exception type> ") + e.what();
  }
  return "<no error>";
}

/// Runs f and returns the IoError message (fails when no IoError is thrown).
template <typename F>
std::string ioErrorOf(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected IoError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected IoError, nothing thrown";
  return {};
}

/// Milliseconds a callable takes.
template <typename F>
double millisecondsOf(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace viren::test
