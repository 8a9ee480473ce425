#pragma once
// Top-down BGRA (Cairo's ARGB32 on little-endian machines) to planar YUV 4:2:0, the input x264
// takes (render/video_encoder.h): ITU-R BT.601 with limited ("TV") range, in 8-bit fixed point,
//   Y  = 16  + ( 66 R + 129 G +  25 B) / 256
//   Cb = 128 + (-38 R -  74 G + 112 B) / 256
//   Cr = 128 + (112 R -  94 G -  18 B) / 256,
// rounded to nearest, Cb and Cr from the mean of each 2x2 block's R, G, B. Alpha is ignored.
// Written here rather than taken from libswscale: the two passes below vectorise and take 0.8 ms
// of CPU a 1280x720 frame where sws_scale takes 3.0 ms (docs/results.md).

#include <cstdint>

namespace ft {

/// One image's three planes and their strides [bytes a row].
struct Yuv420Planes {
  std::uint8_t* y = nullptr;
  std::uint8_t* cb = nullptr;
  std::uint8_t* cr = nullptr;
  int y_stride = 0, cb_stride = 0, cr_stride = 0;
};

/// Converts the width x height BGRA image (`stride_bytes` a row; width and height even) into
/// `out` (width x height luma, width/2 x height/2 chroma).
void bgraToYuv420(const std::uint8_t* bgra, int stride_bytes, int width, int height,
                  const Yuv420Planes& out);

}  // namespace ft
