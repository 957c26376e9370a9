#pragma once
/// \file
/// Counterbalancing the order of conditions across participants: a balanced Latin square.

#include <dpb/core/error.hpp>

#include <cstddef>
#include <vector>

namespace dpb::study {

/// Williams' balanced Latin square for n conditions (Williams 1949): every condition appears once
/// in every position of each block of rows, and every ordered pair of distinct conditions follows
/// immediately equally often (once in the n rows for even n; for odd n the square is followed by
/// its mirror image, 2n rows, each pair twice). Row r is the order of conditions (0-based indices)
/// for participant r, r + rows, r + 2·rows, …
/// Requires 1 ≤ n ≤ 64.
///
///     balanced_latin_square(4) = {0 1 3 2}, {1 2 0 3}, {2 3 1 0}, {3 0 2 1}
inline std::vector<std::vector<std::size_t>> balanced_latin_square(std::size_t n) {
  if (n < 1 || n > 64) dpb::detail::fail("dpb::study::balanced_latin_square", "n = ", n, " must be in [1, 64]");
  // First row 0, 1, n−1, 2, n−2, …; row r adds r to each entry mod n.
  std::vector<std::size_t> first{0};
  for (std::size_t lo = 1, hi = n, k = 1; first.size() < n; ++k)
    first.push_back(k % 2 == 1 ? lo++ : --hi);
  std::vector<std::vector<std::size_t>> rows;
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<std::size_t> row;
    for (std::size_t c : first) row.push_back((c + r) % n);
    rows.push_back(std::move(row));
  }
  if (n % 2 == 1)
    for (std::size_t r = 0; r < n; ++r) rows.emplace_back(rows[r].rbegin(), rows[r].rend());
  return rows;
}

/// The order of conditions for participant number `participant` (0-based, in the order they were
/// enrolled): row `participant mod rows` of `balanced_latin_square(n)`. A study balances fully
/// when the number of participants is a multiple of the rows (n for even n, 2n for odd n).
inline std::vector<std::size_t> condition_order(std::size_t n, std::size_t participant) {
  const auto rows = balanced_latin_square(n);
  return rows[participant % rows.size()];
}

}  // namespace dpb::study
