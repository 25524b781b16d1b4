#pragma once
/// \file WindowedImage.h
/// Values (HU for a CT) to an 8-bit grey image through the slice views' window/level, the same
/// mapping the slice views use (SliceRenderer): level - window/2 is black, level + window/2 white.

#include <QImage>
#include <algorithm>
#include <vector>

#include "viren/ui/WindowLevel.h"

namespace viren {

/// `values` holds `width` x `height` samples, row-major, row 0 first (the image's top row).
inline QImage windowedImage(const std::vector<float>& values, int width, int height,
                            const WindowLevel& wl) {
  QImage img(width, height, QImage::Format_Grayscale8);
  if (width <= 0 || height <= 0 || values.size() < static_cast<std::size_t>(width) * height)
    return {};
  const double lo = wl.level - wl.window / 2, scale = 255.0 / std::max(1e-6, wl.window);
  for (int y = 0; y < height; ++y) {
    uchar* line = img.scanLine(y);
    const float* row = values.data() + static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x)
      line[x] = static_cast<uchar>(std::clamp((row[x] - lo) * scale, 0.0, 255.0));
  }
  return img;
}

}  // namespace viren
