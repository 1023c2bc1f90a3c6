#pragma once
// For "does not allocate" tests: a test binary that links
// counting_new.cpp has its global operator new replaced by one that counts
// every call (malloc/free underneath). Read the count before and after the
// code under test.

namespace smcpc::test {

/// Global operator new calls so far in this process.
long allocations();

}  // namespace smcpc::test
