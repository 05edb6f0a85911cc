#include "cfddem/common/Allocator.hpp"

#include <malloc.h>

namespace cfddem {

void tuneAllocatorForMessages() {
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
}

}  // namespace cfddem
