#include "heap_memory.hpp"

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace convect::streaming {

void return_free_memory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

std::uint64_t heap_in_use() {
#ifdef __GLIBC__
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
#else
  return 0;
#endif
}

}  // namespace convect::streaming
