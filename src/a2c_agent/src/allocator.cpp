#include "a2c_agent/allocator.hpp"

#include <malloc.h>

namespace follow::a2c {

bool keep_freed_memory() {
  bool ok = mallopt(M_MMAP_THRESHOLD, 1 << 30) == 1;
  ok = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1 && ok;
  ok = mallopt(M_ARENA_MAX, 1) == 1 && ok;
  return ok;
}

}  // namespace follow::a2c
