#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

#include "interpreter/cli.hpp"

namespace {

// A 1 MB program becomes some 30 MB of AST; faulting that in 4 KiB pages costs more than parsing
// it (docs/performance.md). Keep the heap in one growing arena (no per-block mmap, no trimming)
// and ask for transparent huge pages on its first 64 MiB, so that the kernel faults it in 2 MiB at
// a time. Only advice: where huge pages are off, nothing changes.
void prepare_heap() {
  constexpr std::size_t reserve = std::size_t(64) << 20;
  constexpr std::uintptr_t huge_page = std::uintptr_t(2) << 20;
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  void* block = std::malloc(reserve);
  if (!block) return;
  const auto begin = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t aligned = (begin + huge_page - 1) & ~(huge_page - 1);
  const std::uintptr_t end = (begin + reserve) & ~(huge_page - 1);
  if (end > aligned) madvise(reinterpret_cast<void*>(aligned), end - aligned, MADV_HUGEPAGE);
  std::free(block);
  // Below `aligned` the heap has small pages: the program's text and the first megabyte of its
  // tree would be faulted in 4 KiB at a time there. A never-touched filler keeps the allocations
  // from here on above it (its pages stay unmapped, so it costs no memory).
  constexpr std::size_t chunk_header = 2 * sizeof(std::size_t);
  if (aligned - begin > 2 * chunk_header) {
    [[maybe_unused]] volatile void* filler = std::malloc(aligned - begin - chunk_header);
  }
}

}  // namespace

int main(int argc, char** argv) {
  prepare_heap();
  return slp::run_cli(argc, argv);
}
