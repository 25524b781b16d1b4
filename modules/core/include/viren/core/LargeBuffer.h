#pragma once
/// \file LargeBuffer.h
/// Zeroed memory for voxel-sized buffers. Large blocks are 2 MiB aligned and marked for
/// transparent huge pages: on virtual machines the first-touch page faults of 4 KiB pages dominate
/// work on CT-sized grids (measured: 400 ms of a 500 ms DICOM load of 100 MB; 190 ms of a 0.6 s
/// thinning for a 41 MB scratch grid).

#include <cstddef>
#include <memory>

namespace viren {

/// Zeroed block of `bytes` (huge-page aligned when at least 8 MiB). Free with freeLarge.
/// Throws std::bad_alloc.
void* allocateZeroedLarge(std::size_t bytes);
void freeLarge(void* p) noexcept;

/// A zeroed array of trivially copyable T in such memory.
template <class T>
class LargeBuffer {
 public:
  LargeBuffer() = default;
  explicit LargeBuffer(std::size_t count)
      : data_(static_cast<T*>(allocateZeroedLarge(count * sizeof(T)))), size_(count) {}
  T* data() { return data_.get(); }
  const T* data() const { return data_.get(); }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return data_.get()[i]; }
  const T& operator[](std::size_t i) const { return data_.get()[i]; }

 private:
  struct Free {
    void operator()(T* p) const noexcept { freeLarge(p); }
  };
  std::unique_ptr<T, Free> data_;
  std::size_t size_ = 0;
};

}  // namespace viren
