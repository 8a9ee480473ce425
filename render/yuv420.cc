#include "render/yuv420.h"

#include <cstddef>

namespace ft {
namespace {

// The bias keeps every sum positive, so the shifts round the same way for every colour.
constexpr int kLumaBias = (16 << 8) + 128;           // 16, and one half, in 1/256
constexpr int kChromaBias = (128 << 10) + (1 << 9);  // 128, and one half, in 1/1024 (4 pixels)

}  // namespace

void bgraToYuv420(const std::uint8_t* bgra, int stride_bytes, int width, int height,
                  const Yuv420Planes& out) {
  for (int r = 0; r < height; ++r) {
    const std::uint8_t* s = bgra + static_cast<std::ptrdiff_t>(r) * stride_bytes;
    std::uint8_t* y = out.y + static_cast<std::ptrdiff_t>(r) * out.y_stride;
    for (int x = 0; x < width; ++x) {
      const int b = s[4 * x], g = s[4 * x + 1], red = s[4 * x + 2];
      y[x] = static_cast<std::uint8_t>((66 * red + 129 * g + 25 * b + kLumaBias) >> 8);
    }
  }
  for (int r = 0; r < height / 2; ++r) {
    const std::uint8_t* s0 = bgra + static_cast<std::ptrdiff_t>(2 * r) * stride_bytes;
    const std::uint8_t* s1 = s0 + stride_bytes;
    std::uint8_t* cb = out.cb + static_cast<std::ptrdiff_t>(r) * out.cb_stride;
    std::uint8_t* cr = out.cr + static_cast<std::ptrdiff_t>(r) * out.cr_stride;
    for (int x = 0; x < width / 2; ++x) {
      // Sums of the 2x2 block: 4 times the mean.
      const int b = s0[8 * x] + s0[8 * x + 4] + s1[8 * x] + s1[8 * x + 4];
      const int g = s0[8 * x + 1] + s0[8 * x + 5] + s1[8 * x + 1] + s1[8 * x + 5];
      const int red = s0[8 * x + 2] + s0[8 * x + 6] + s1[8 * x + 2] + s1[8 * x + 6];
      cb[x] = static_cast<std::uint8_t>((-38 * red - 74 * g + 112 * b + kChromaBias) >> 10);
      cr[x] = static_cast<std::uint8_t>((112 * red - 94 * g - 18 * b + kChromaBias) >> 10);
    }
  }
}

}  // namespace ft
