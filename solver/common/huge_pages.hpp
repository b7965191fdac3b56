#pragma once
// Large arrays on transparent huge pages. The lattice's population blocks are hundreds of MB
// that the boundary links read and write at scattered places: with 4 KiB pages nearly every
// such access also misses the TLB (a page walk before the cache miss), with 2 MiB pages the
// TLB covers gigabytes. Debian's kernel gives huge pages only to regions that ask for them
// (transparent_hugepage = madvise), which these functions do; where the kernel refuses, the
// memory is ordinary pages, the same values.
#include <cstddef>

namespace rwmi {

// At least `bytes` bytes, aligned to 2 MiB when bytes >= 2 MiB (then marked MADV_HUGEPAGE
// before any page is touched, so the first touch places huge pages), else to 64 bytes.
// Throws std::bad_alloc when the memory is not there.
void* allocate_large(std::size_t bytes);
// Frees memory from allocate_large; `bytes` must be the size asked for.
void release_large(void* p, std::size_t bytes) noexcept;

}  // namespace rwmi
