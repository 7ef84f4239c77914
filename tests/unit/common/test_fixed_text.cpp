// FixedText (common/fixed_text.hpp): formats as snprintf does, cuts text at
// its capacity, converts to std::string, and allocates nothing itself.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "kestrel/common/fixed_text.hpp"
#include "kestrel_nodes/alloc_counter.hpp"

using kestrel::FixedText;

TEST(FixedText, FormatsAsAnOstreamAndToStringDo) {
  std::ostringstream os;
  os << 1.25 << " " << 2.0 << " " << 1e-7;
  EXPECT_EQ(FixedText<64>::format("%g %g %g", 1.25, 2.0, 1e-7).str(), os.str());
  EXPECT_EQ(FixedText<64>::format("%f", 40.0).str(), std::to_string(40.0));
  EXPECT_EQ(FixedText<64>::format("step %zu: %s", size_t{3}, "x").str(), "step 3: x");
}

TEST(FixedText, CutsAtItsCapacity) {
  const FixedText<8> a("abcdefghij");
  EXPECT_EQ(a.str(), "abcdefg");
  EXPECT_EQ(a.size(), 7u);
  const std::string word(6, 'a');  // not known at compile time: GCC would warn of the (intended) cut
  const FixedText<8> b = FixedText<8>::format("%s-%d", word.c_str(), static_cast<int>(word.size()) * 1000);
  EXPECT_EQ(b.str(), "aaaaaa-");
  EXPECT_EQ(b.size(), 7u);
  EXPECT_TRUE(FixedText<8>().empty());
}

TEST(FixedText, ConvertsToAndFromStdString) {
  const std::string long_text(100, 'x');
  const FixedText<256> t(long_text);
  const std::string back = t;
  EXPECT_EQ(back, long_text);
  std::ostringstream os;
  os << t;
  EXPECT_EQ(os.str(), long_text);
  EXPECT_TRUE(t == long_text.c_str());
}

TEST(FixedText, AllocatesNothing) {
  namespace alloc = kestrel_nodes::alloc;
  size_t total = 0;
  const uint64_t before = alloc::count();
  {
    alloc::ArmedScope armed;
    for (int i = 0; i < 100; ++i) {
      const FixedText<256> t = FixedText<256>::format("following %s for %f s, taking off to %g m", "minimum_snap",
                                                      12.5 * i, 0.01 * i);
      total += t.size();
    }
  }
  EXPECT_EQ(alloc::count() - before, 0u);
  EXPECT_GT(total, 0u);
}
