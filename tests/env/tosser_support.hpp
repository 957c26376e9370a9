#pragma once
// Helpers shared by the Tosser tests (tosser_test.cpp, tosser_published_test.cpp).

#include <Eigen/Core>
#include <catch2/catch.hpp>

#include <exception>
#include <initializer_list>
#include <string>

namespace dpb_test {

inline Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v(i++) = x;
  return v;
}

/// The message of the exception of type E that f() throws; fails the test if f throws nothing
/// or something else.
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("threw another exception: " << e.what());
  }
  FAIL("threw nothing");
  return {};
}

}  // namespace dpb_test
