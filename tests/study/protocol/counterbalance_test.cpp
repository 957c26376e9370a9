// balanced_latin_square and condition_order: Williams' design, checked by counting.

#include <dpb/study/counterbalance.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace {

using square = std::vector<std::vector<std::size_t>>;

/// Every property the header documents for n conditions.
void check_balanced(std::size_t n) {
  INFO("n = " << n);
  const square rows = dpb::study::balanced_latin_square(n);
  const std::size_t expected_rows = n % 2 == 0 ? n : 2 * n;
  REQUIRE(rows.size() == expected_rows);

  std::vector<std::size_t> identity(n);
  std::iota(identity.begin(), identity.end(), std::size_t{0});
  for (const auto& row : rows) {
    REQUIRE(row.size() == n);
    std::vector<std::size_t> sorted = row;
    std::sort(sorted.begin(), sorted.end());
    CHECK(sorted == identity);  // a permutation of 0 … n − 1
  }

  // Each block of n rows is a Latin square: every condition once in every position.
  for (std::size_t block = 0; block < rows.size() / n; ++block)
    for (std::size_t pos = 0; pos < n; ++pos) {
      std::vector<int> seen(n, 0);
      for (std::size_t r = block * n; r < (block + 1) * n; ++r) ++seen[rows[r][pos]];
      INFO("block " << block << ", position " << pos);
      CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
    }

  // Every ordered pair (a directly before b, a ≠ b) equally often: once for even n, twice for odd.
  std::vector<std::vector<int>> follows(n, std::vector<int>(n, 0));
  for (const auto& row : rows)
    for (std::size_t pos = 0; pos + 1 < n; ++pos) ++follows[row[pos]][row[pos + 1]];
  const int times = n % 2 == 0 ? 1 : 2;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) {
      INFO("pair " << a << " -> " << b);
      CHECK(follows[a][b] == (a == b ? 0 : times));
    }

  // condition_order cycles with period rows.
  for (std::size_t p = 0; p < 3 * rows.size(); ++p) {
    INFO("participant " << p);
    CHECK(dpb::study::condition_order(n, p) == rows[p % rows.size()]);
  }
}

}  // namespace

TEST_CASE("balanced Latin square: n = 1 is the single order {0}", "[study][counterbalance]") {
  CHECK(dpb::study::balanced_latin_square(1) == square{{0}, {0}});
  check_balanced(1);
  CHECK(dpb::study::condition_order(1, 7) == std::vector<std::size_t>{0});
}

TEST_CASE("balanced Latin square: n = 2 alternates the two orders", "[study][counterbalance]") {
  CHECK(dpb::study::balanced_latin_square(2) == square{{0, 1}, {1, 0}});
  check_balanced(2);
  CHECK(dpb::study::condition_order(2, 0) == std::vector<std::size_t>{0, 1});
  CHECK(dpb::study::condition_order(2, 1) == std::vector<std::size_t>{1, 0});
  CHECK(dpb::study::condition_order(2, 8) == std::vector<std::size_t>{0, 1});
}

TEST_CASE("balanced Latin square: n = 3 is the square and its mirror, 6 rows", "[study][counterbalance]") {
  check_balanced(3);
}

TEST_CASE("balanced Latin square: n = 4 is the documented square", "[study][counterbalance]") {
  CHECK(dpb::study::balanced_latin_square(4) == square{{0, 1, 3, 2}, {1, 2, 0, 3}, {2, 3, 1, 0}, {3, 0, 2, 1}});
  check_balanced(4);
}

TEST_CASE("balanced Latin square: n = 5 and 6", "[study][counterbalance]") {
  check_balanced(5);
  check_balanced(6);
}

TEST_CASE("balanced Latin square: every n up to 64 balances", "[study][counterbalance]") {
  for (std::size_t n = 7; n <= 64; ++n) check_balanced(n);
}

TEST_CASE("balanced Latin square: n outside [1, 64] is refused", "[study][counterbalance][errors]") {
  CHECK_THROWS_AS(dpb::study::balanced_latin_square(0), dpb::invalid_argument);
  CHECK_THROWS_AS(dpb::study::balanced_latin_square(65), dpb::invalid_argument);
  CHECK_THROWS_WITH(dpb::study::balanced_latin_square(0), Catch::Contains("n = 0"));
  CHECK_THROWS_AS(dpb::study::condition_order(0, 0), dpb::invalid_argument);
}
