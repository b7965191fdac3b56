#include "solver/common/huge_pages.hpp"

#include <sys/mman.h>

#include <new>

namespace rwmi {
namespace {

constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::align_val_t kLine{64};

}  // namespace

void* allocate_large(std::size_t bytes) {
  if (bytes < kHugePage) return ::operator new(bytes, kLine);
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = ::operator new (rounded, std::align_val_t{kHugePage});
  // Advice only: a kernel without transparent huge pages keeps ordinary pages.
  madvise(p, rounded, MADV_HUGEPAGE);
  return p;
}

void release_large(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugePage)
    ::operator delete(p, kLine);
  else
    ::operator delete (p, std::align_val_t{kHugePage});
}

}  // namespace rwmi
