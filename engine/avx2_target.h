#pragma once
// Code compiled for AVX2 beside the portable build's, chosen at run time (the kernels in
// engine/ocp/dispatched_kernels.cc and terrain/terrain.cc): FT_AVX2_KERNELS says whether this
// compiler and target can have it; the functions between FT_BEGIN_AVX2_TARGET and
// FT_END_AVX2_TARGET are compiled for AVX2, which has no FMA, so that in the portable build every
// product and sum rounds as the two-lane code's do. (The native build, -march=native, may fuse
// products and sums on either path; its bits are its own.) Call them only where
// ft::ocp::kernels::avx2Available() is true.

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define FT_AVX2_KERNELS 1
#include <immintrin.h>
#if defined(__clang__)
#define FT_BEGIN_AVX2_TARGET \
  _Pragma("clang attribute push(__attribute__((target(\"avx2\"))), apply_to = function)")
#define FT_END_AVX2_TARGET _Pragma("clang attribute pop")
#else
#define FT_BEGIN_AVX2_TARGET _Pragma("GCC push_options") _Pragma("GCC target(\"avx2\")")
#define FT_END_AVX2_TARGET _Pragma("GCC pop_options")
#endif
#else
#define FT_AVX2_KERNELS 0
#endif
