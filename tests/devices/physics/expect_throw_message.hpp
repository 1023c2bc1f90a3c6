#pragma once
// Checks that a call throws std::invalid_argument whose message contains
// every given fragment (the values and the name of what is wrong).

#include <gtest/gtest.h>

#include <initializer_list>
#include <stdexcept>
#include <string>

namespace smcpc::devices::testing {

template <class F>
void expect_invalid_argument(F&& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "no std::invalid_argument thrown";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* frag : fragments) {
      EXPECT_NE(what.find(frag), std::string::npos)
          << "message \"" << what << "\" lacks \"" << frag << "\"";
    }
  }
}

}  // namespace smcpc::devices::testing
