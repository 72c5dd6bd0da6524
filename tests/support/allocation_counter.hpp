#pragma once

// Counts heap allocations, for tests that a hot path does not allocate. Linking the
// react_allocation_counter library into a test binary interposes malloc (glibc: a program may
// define malloc and forward to __libc_malloc; operator new and Eigen allocate through it).
namespace react::test {

// The number of malloc calls so far in this process.
long heap_allocations();

}  // namespace react::test
