// Counts heap allocations: malloc/calloc/realloc are interposed (glibc; Eigen, Bullet's
// btAlignedAlloc and operator new end there) by src/alloc_counter.cpp. Link the OBJECT library
// grapple_test_alloc_counter into the test executable, in its own binary, since it replaces
// malloc for the whole process.
#pragma once

namespace grapple::test_support {

// malloc + calloc + realloc calls in this process so far.
long allocationCount();

}  // namespace grapple::test_support
