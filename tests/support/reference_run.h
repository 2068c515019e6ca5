// A fixture whose suite trains one reference run before its first test and
// keeps it for all of them (the process tests that compare other runs with
// it). TrainReference is a function (or a lambda without captures) that
// trains it and returns what the tests compare with, as Reference(): a run
// folder, or its parameters.
//
//   using EsLstm = testing::ReferenceRunTest<[] { return Train("lstm-reference", 1); }>;
//   class Liveness : public testing::ReferenceRunTest<TrainLivenessReference> { ... };
#pragma once

#include <string>

#include <gtest/gtest.h>

namespace strider::testing {

template <auto TrainReference>
class ReferenceRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { reference_ = new std::string(TrainReference()); }
  static void TearDownTestSuite() {
    delete reference_;
    reference_ = nullptr;
  }
  static const std::string& Reference() { return *reference_; }

 private:
  static inline std::string* reference_ = nullptr;
};

}  // namespace strider::testing
