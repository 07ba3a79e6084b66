#include "posesynth/core/large_buffer_allocator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <thread>

// The end of the program's data: glibc's main heap lies between it and the
// program break (man 3 end).
extern char end;

namespace posesynth {
namespace {

// Whether malloc is glibc's: the sanitizers bring allocators of their own.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kGlibcMalloc = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
constexpr bool kGlibcMalloc = false;
#else
constexpr bool kGlibcMalloc = true;
#endif
#else
constexpr bool kGlibcMalloc = true;
#endif

// A block of more than a thread arena's 64 MiB heap, allocated, written and
// freed on a worker thread, as torch's activations and llvmpipe's buffers
// are in the programs' frame threads: it must come from the main heap,
// which keeps it for the next one, not from a mapping of its own.
TEST(LargeBufferAllocatorTest, AWorkerThreadsLargeBlockComesFromTheMainHeap) {
  if (!kGlibcMalloc) {
    GTEST_SKIP() << "the sanitizer replaces glibc's allocator";
  }
  ConfigureAllocatorForLargeBuffers();
  constexpr size_t kBytes = size_t{96} << 20;
  uintptr_t block = 0;
  uintptr_t heap_end = 0;
  std::thread worker([&] {
    char* p = static_cast<char*>(std::malloc(kBytes));
    ASSERT_NE(p, nullptr);
    std::memset(p, 1, kBytes);
    block = reinterpret_cast<uintptr_t>(p);
    heap_end = reinterpret_cast<uintptr_t>(sbrk(0));
    std::free(p);
  });
  worker.join();
  EXPECT_GE(block, reinterpret_cast<uintptr_t>(&end));
  EXPECT_LE(block + kBytes, heap_end)
      << "the block was mapped on its own, above the program break";
}

}  // namespace
}  // namespace posesynth
