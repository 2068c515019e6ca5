// EXPECT_OK(x) and ASSERT_OK(x) for a Status or a StatusOr: on failure they
// print the expression, the error's kind and its message, where
// EXPECT_TRUE(x.ok()) prints only "false".
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "base/status.h"

namespace strider::testing {

inline Status StatusOf(const Status& s) { return s; }
template <typename T>
Status StatusOf(const StatusOr<T>& s) {
  return s.status();
}

// "kind 3: message", for a failure's report.
inline std::string Describe(const Status& s) {
  return "kind " + std::to_string(static_cast<int>(s.code())) + ": " + s.message();
}

}  // namespace strider::testing

// (gtest's own blocker keeps an `if` around the macro from taking its `else`.)
#define STRIDER_STATUS_OK_(expr, fail)                                              \
  GTEST_AMBIGUOUS_ELSE_BLOCKER_                                                     \
  if (const ::strider::Status strider_status_ = ::strider::testing::StatusOf(expr); \
      strider_status_.ok()) {                                                       \
  } else                                                                            \
    fail() << #expr << " failed, " << ::strider::testing::Describe(strider_status_)

// Evaluate `expr` once; on error, a non-fatal failure naming it and its message.
#define EXPECT_OK(expr) STRIDER_STATUS_OK_(expr, ADD_FAILURE)
// The same, fatal: the test returns.
#define ASSERT_OK(expr) STRIDER_STATUS_OK_(expr, GTEST_FAIL)
