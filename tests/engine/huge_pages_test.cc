// engine/huge_pages.h: a buffer from a megabyte up starts on a 2 MB boundary (so that the kernel
// can back it with huge pages), and buffers above and below that size hold what is written to
// them through growth, copies and shrinking, as any std::vector's (under ASan, a buffer freed
// by the wrong function of the two fails here).
#include "engine/huge_pages.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace ft {
namespace {

using Buffer = std::vector<double, HugePageAllocator<double>>;

TEST(HugePageAllocator, ALargeBufferStartsOnAHugePageBoundary) {
  const Buffer big(HugePageAllocator<double>::kThreshold / sizeof(double) + 1, 1.5);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.data()) % HugePageAllocator<double>::kHugePage,
            0u);
}

TEST(HugePageAllocator, BuffersOfEverySizeHoldTheirValuesThroughGrowthAndCopies) {
  Buffer v;
  for (int i = 0; i < 300000; ++i) v.push_back(0.5 * i);  // 2.4 MB: crosses the threshold
  const Buffer copy = v;
  ASSERT_EQ(copy.size(), 300000u);
  for (int i = 0; i < 300000; i += 997) EXPECT_EQ(copy[i], 0.5 * i) << i;
  v.resize(10);
  v.shrink_to_fit();  // back below the threshold
  EXPECT_EQ(v.back(), 4.5);
  EXPECT_EQ(v.front(), 0.0);
}

}  // namespace
}  // namespace ft
