#pragma once
// Counting the heap allocations a piece of code makes, to prove that a
// function "allocates nothing per call" (conventions.md, habit 5). Link the
// object library vdt::test_allocation_counter into a test binary: it
// replaces malloc, calloc and realloc of that binary (forwarding to glibc's),
// which catches operator new (libstdc++'s calls malloc) and Eigen's dynamic
// matrices (which call malloc directly) alike. Not available under
// AddressSanitizer, which owns malloc itself: counting_available() is false
// there and a test should skip.

namespace vdt::test {

/// Whether the hook is in this binary and counting works.
bool counting_available();

/// Allocations (malloc, calloc, realloc, operator new) made by every thread
/// since the process started; always 0 when !counting_available().
long allocations_so_far();

/// Counts the allocations made during its lifetime.
class AllocationCount {
 public:
  AllocationCount() : start_(allocations_so_far()) {}
  /// Allocations since construction.
  long count() const { return allocations_so_far() - start_; }

 private:
  long start_;
};

}  // namespace vdt::test
