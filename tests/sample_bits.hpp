// sample_bits.hpp - two sample lists compared bit for bit, every trajectory column: what
// the tests of results that must not depend on threads or on pieces share.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/sim/simulator.hpp"

namespace jibsim::test {

/// Every column of two sample lists, bit for bit (a NaN as the same NaN, -0 apart from
/// 0); the first difference.
inline testing::AssertionResult same_bits(const std::vector<Sample>& a, const std::vector<Sample>& b) {
  if (a.size() != b.size()) return testing::AssertionFailure() << "rows " << a.size() << " vs " << b.size();
  for (std::size_t k = 0; k < a.size(); ++k)
    for (const Column& c : trajectory_columns()) {
      const double x = c.get(a[k]), y = c.get(b[k]);
      std::uint64_t bx, by;
      std::memcpy(&bx, &x, sizeof bx), std::memcpy(&by, &y, sizeof by);
      if (bx != by)
        return testing::AssertionFailure()
               << "row " << k << " (t = " << a[k].t << ") column " << c.name << ": " << x << " vs " << y;
    }
  return testing::AssertionSuccess();
}

}  // namespace jibsim::test
