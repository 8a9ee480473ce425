// BGRA to YUV 4:2:0 (render/yuv420.h) against the BT.601 definition in floating point: luma per
// pixel and chroma per 2x2 block within one code of it, over the corners of the colour cube and
// random colours; the TV range's end points exactly.

#include "render/yuv420.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace ft {
namespace {

constexpr int kWidth = 64, kHeight = 32;
constexpr double kCodeTolerance = 1.0;  // fixed point against exact arithmetic, one 8-bit code

struct Ycc {
  double y, cb, cr;
};

/// ITU-R BT.601, limited range: Kr = 0.299, Kb = 0.114; Y in [16, 235], Cb and Cr in [16, 240].
Ycc bt601(double r, double g, double b) {
  const double luma = 0.299 * r + 0.587 * g + 0.114 * b;  // in [0, 255]
  return {16.0 + 219.0 * luma / 255.0, 128.0 + 224.0 * (b - luma) / (1.772 * 255.0),
          128.0 + 224.0 * (r - luma) / (1.402 * 255.0)};
}

struct Converted {
  std::vector<std::uint8_t> y, cb, cr;
};

Converted convert(const std::vector<std::uint8_t>& bgra) {
  Converted c{std::vector<std::uint8_t>(kWidth * kHeight),
              std::vector<std::uint8_t>(kWidth * kHeight / 4),
              std::vector<std::uint8_t>(kWidth * kHeight / 4)};
  bgraToYuv420(bgra.data(), kWidth * 4, kWidth, kHeight,
               {c.y.data(), c.cb.data(), c.cr.data(), kWidth, kWidth / 2, kWidth / 2});
  return c;
}

TEST(Yuv420, MatchesBt601WithinOneCode) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> bgra(kWidth * kHeight * 4);
  for (std::size_t i = 0; i < bgra.size(); ++i) bgra[i] = static_cast<std::uint8_t>(byte(rng));
  // The first 8 pixels of row 0, each repeated in a 2x2 block: the cube's corners.
  for (int k = 0; k < 8; ++k) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        std::uint8_t* p = &bgra[((dy * kWidth) + 2 * k + dx) * 4];
        p[0] = (k & 1) ? 255 : 0;
        p[1] = (k & 2) ? 255 : 0;
        p[2] = (k & 4) ? 255 : 0;
      }
    }
  }
  const Converted c = convert(bgra);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::uint8_t* p = &bgra[(y * kWidth + x) * 4];
      const Ycc want = bt601(p[2], p[1], p[0]);
      ASSERT_NEAR(c.y[y * kWidth + x], want.y, kCodeTolerance) << "luma at " << x << ", " << y;
    }
  }
  for (int y = 0; y < kHeight / 2; ++y) {
    for (int x = 0; x < kWidth / 2; ++x) {
      double r = 0, g = 0, b = 0;
      for (int k = 0; k < 4; ++k) {
        const std::uint8_t* p = &bgra[((2 * y + k / 2) * kWidth + 2 * x + k % 2) * 4];
        b += p[0] / 4.0;
        g += p[1] / 4.0;
        r += p[2] / 4.0;
      }
      const Ycc want = bt601(r, g, b);
      ASSERT_NEAR(c.cb[y * kWidth / 2 + x], want.cb, kCodeTolerance) << "Cb at " << x << ", " << y;
      ASSERT_NEAR(c.cr[y * kWidth / 2 + x], want.cr, kCodeTolerance) << "Cr at " << x << ", " << y;
    }
  }
}

TEST(Yuv420, BlackAndWhiteAreTheEndsOfTheTvRange) {
  std::vector<std::uint8_t> bgra(kWidth * kHeight * 4, 255);
  Converted c = convert(bgra);
  EXPECT_EQ(c.y[0], 235);
  EXPECT_EQ(c.cb[0], 128);
  EXPECT_EQ(c.cr[0], 128);
  for (std::size_t i = 0; i < bgra.size(); i += 4) bgra[i] = bgra[i + 1] = bgra[i + 2] = 0;
  c = convert(bgra);
  EXPECT_EQ(c.y[0], 16);
  EXPECT_EQ(c.cb[0], 128);
  EXPECT_EQ(c.cr[0], 128);
}

}  // namespace
}  // namespace ft
