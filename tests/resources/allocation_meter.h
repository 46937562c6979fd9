// Counts the bytes live on the C++ heap and their high-water mark, by replacing
// the global operator new and delete of the test binary (allocation_meter.cc).
// The decoder allocates only through the standard containers, so this sees
// all of its memory except zstd's decompression context (COEF mode 1), which
// zstd takes with malloc: a fixed ~100 KiB (ZSTD_estimateDCtxSize), well
// inside the constant term of the bound being tested, since one-shot
// decompression writes straight into the caller's buffer and allocates no
// window.
#ifndef CSRBF_TESTS_RESOURCES_ALLOCATION_METER_H_
#define CSRBF_TESTS_RESOURCES_ALLOCATION_METER_H_

#include <cstddef>

namespace csrbf::testing {

// Bytes currently allocated through operator new (usable sizes, so slightly
// more than requested).
size_t LiveHeapBytes();

// Sets the high-water mark to the current live bytes and returns it.
size_t ResetHeapPeak();

// The largest LiveHeapBytes() since the last ResetHeapPeak().
size_t HeapPeak();

// Allocations made through operator new since the process started.
size_t AllocationCount();

// Failure injection, for the out-of-memory tests: the allocation `n`
// allocations from now fails (operator new throws std::bad_alloc, the
// nothrow forms return null), and so does every later one when
// `persistent`. FailAllocations(-1) stops failing (the default).
void FailAllocations(long n, bool persistent = false);

}  // namespace csrbf::testing

#endif  // CSRBF_TESTS_RESOURCES_ALLOCATION_METER_H_
