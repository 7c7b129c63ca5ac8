#pragma once
// Counts every heap allocation in the process (malloc, calloc, realloc, memalign and
// therefore operator new), so tests can prove that a step loop allocates nothing.
// Test instrumentation only: the counter is the one global in the project.
namespace hopslope::testing {

long long allocation_count();
// False when the counter is compiled out (sanitizer builds own malloc).
bool allocation_counting_enabled();

}  // namespace hopslope::testing
