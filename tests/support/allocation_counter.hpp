#pragma once
// Counts heap allocations in a test binary that links allocation_counter.cpp: operator new
// in every build, and malloc, calloc, realloc, posix_memalign and aligned_alloc (Eigen's
// route to the heap) where no sanitizer owns malloc. One binary per such test: the
// replacements are global.

namespace kfloc::testing {

long allocations();
// Whether malloc and its relatives are counted too (false under ASan).
bool counts_malloc();

}  // namespace kfloc::testing
