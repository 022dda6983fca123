#pragma once
// The one allocation counter of the unit tests: allocation_counter.cpp replaces the global
// operator new of a test binary (add it to the binary's SOURCES) and counts every call, so a
// test can assert that a 1 kHz path makes none.
namespace hexapod::test {

/// Heap allocations (calls of any global operator new) since the program started.
long allocationCount() noexcept;

/// Allocations made while running `f`.
template <class F>
long allocationsDuring(F&& f) {
  const long before = allocationCount();
  f();
  return allocationCount() - before;
}

}  // namespace hexapod::test
