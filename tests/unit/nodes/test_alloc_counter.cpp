// The allocation counter (kestrel_nodes/alloc_counter.hpp): what it counts
// (operator new, container growth, Eigen, C library code, every allocation
// function it replaces) and what it does not (a disarmed thread, another
// thread that is not armed).
#include <gtest/gtest.h>

#include <malloc.h>  // memalign, pvalloc

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "kestrel_nodes/alloc_counter.hpp"

namespace alloc = kestrel_nodes::alloc;

namespace {

// Makes the compiler assume p is used, so an allocation and its release
// cannot be optimised away (GCC removes a new/delete or malloc/free pair
// whose memory is never read).
void keep(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

// Allocations counted while f runs on this thread, armed.
template <typename F>
uint64_t countedArmed(F&& f) {
  const uint64_t before = alloc::count();
  alloc::arm();
  f();
  alloc::disarm();
  return alloc::count() - before;
}

}  // namespace

TEST(AllocCounter, CountsOperatorNew) {
  const uint64_t n = countedArmed([] {
    int* p = new int(7);
    keep(p);
    delete p;
  });
  EXPECT_EQ(n, 1u);
}

TEST(AllocCounter, CountsEveryGrowthOfAVector) {
  std::vector<double> v;
  uint64_t growths = 0;
  const uint64_t n = countedArmed([&] {
    for (int i = 0; i < 100; ++i) {
      const size_t capacity = v.capacity();
      v.push_back(i);
      if (v.capacity() != capacity) ++growths;
    }
  });
  EXPECT_GT(growths, 1u);
  EXPECT_EQ(n, growths);
}

TEST(AllocCounter, CountsAnEigenDynamicVector) {
  const uint64_t n = countedArmed([] {
    Eigen::VectorXd v(10);
    keep(v.data());
  });
  EXPECT_EQ(n, 1u);
}

TEST(AllocCounter, CountsAllocationsInsideTheCLibrary) {
  const uint64_t n = countedArmed([] {
    char* s = strdup("allocated by glibc");
    keep(s);
    std::free(s);
  });
  EXPECT_EQ(n, 1u);
}

TEST(AllocCounter, CountsEachReplacedFunctionOnce) {
  struct Case {
    const char* name;
    void* (*allocate)();
  };
  const Case cases[] = {
      {"malloc", [] { return std::malloc(24); }},
      {"calloc", [] { return std::calloc(3, 8); }},
      {"realloc of nullptr", [] { return std::realloc(nullptr, 24); }},
      {"reallocarray of nullptr", [] { return reallocarray(nullptr, 3, 8); }},
      {"aligned_alloc", [] { return std::aligned_alloc(64, 128); }},
      {"memalign", [] { return memalign(64, 24); }},
      {"posix_memalign",
       []() -> void* {
         void* p = nullptr;
         return posix_memalign(&p, 64, 24) == 0 ? p : nullptr;
       }},
      {"valloc", [] { return valloc(24); }},
      {"pvalloc", [] { return pvalloc(24); }},
  };
  for (const Case& c : cases) {
    void* p = nullptr;
    const uint64_t n = countedArmed([&] {
      p = c.allocate();
      keep(p);
    });
    EXPECT_NE(p, nullptr) << c.name;
    EXPECT_EQ(n, 1u) << c.name;
    std::free(p);
  }
  // realloc of a block counts too (it may move it).
  void* p = std::malloc(16);
  const uint64_t n = countedArmed([&] {
    p = std::realloc(p, 4096);
    keep(p);
  });
  EXPECT_EQ(n, 1u) << "realloc of a block";
  std::free(p);
}

TEST(AllocCounter, PosixMemalignRefusesABadAlignmentAsGlibcDoes) {
  void* p = nullptr;
  EXPECT_EQ(posix_memalign(&p, 24, 64), EINVAL);  // not a power of two
  EXPECT_EQ(posix_memalign(&p, 4, 64), EINVAL);   // below sizeof(void*)
  EXPECT_EQ(p, nullptr);
  ASSERT_EQ(posix_memalign(&p, 256, 64), 0);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % 256, 0u);
  std::free(p);
}

TEST(AllocCounter, CountsNothingWhileDisarmed) {
  ASSERT_FALSE(alloc::armed());
  const uint64_t before = alloc::count();
  int* p = new int(1);
  keep(p);
  delete p;
  std::vector<int> v(1000, 3);
  keep(v.data());
  char* s = strdup("not counted");
  keep(s);
  std::free(s);
  EXPECT_EQ(alloc::count() - before, 0u);
}

TEST(AllocCounter, ArmedScopeArmsAndRestores) {
  ASSERT_FALSE(alloc::armed());
  {
    alloc::ArmedScope outer;
    EXPECT_TRUE(alloc::armed());
    {
      alloc::ArmedScope inner;
      EXPECT_TRUE(alloc::armed());
    }
    EXPECT_TRUE(alloc::armed()) << "the inner scope must leave the outer one armed";
  }
  EXPECT_FALSE(alloc::armed());
}

// Another thread allocates while this one is armed and waits without
// allocating: counted only when that thread arms itself.
TEST(AllocCounter, CountsOnlyArmedThreads) {
  for (const bool other_armed : {false, true}) {
    std::atomic<int> stage{0};  // 0: wait, 1: allocate, 2: done
    std::thread other([&] {
      while (stage.load() != 1) std::this_thread::yield();
      if (other_armed) alloc::arm();
      for (int i = 0; i < 10; ++i) {
        int* p = new int(i);
        keep(p);
        delete p;
      }
      alloc::disarm();
      stage.store(2);
    });
    const uint64_t n = countedArmed([&] {
      stage.store(1);
      while (stage.load() != 2) std::this_thread::yield();
    });
    other.join();
    EXPECT_EQ(n, other_armed ? 10u : 0u) << (other_armed ? "armed" : "unarmed") << " other thread";
  }
}
