#include <dpb/detail/parallel.hpp>
#include <dpb/detail/progress.hpp>
#include <dpb/env/driver.hpp>
#include <dpb/env/trajectory_store.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

// A fresh directory per test case (ctest runs test cases as separate processes, maybe at once).
struct temp_dir {
  fs::path path;
  temp_dir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("dpb_store_test_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~temp_dir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// Redirects std::cerr into a string for the lifetime of the object.
struct cerr_capture {
  std::ostringstream text;
  std::streambuf* old;
  cerr_capture() : old(std::cerr.rdbuf(text.rdbuf())) {}
  ~cerr_capture() { std::cerr.rdbuf(old); }
};

std::vector<unsigned char> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const fs::path& p, const std::vector<unsigned char>& b) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

// A small environment that counts its calls and whose parameters and dimension can be changed.
struct counting_env {
  static constexpr std::string_view name = "counting";
  std::string params = "p1";
  Eigen::Index d = 3;
  std::atomic<long>* calls = nullptr;
  Eigen::Index dim() const { return d; }
  std::string parameters() const { return params; }
  Eigen::VectorXd sample_features(std::uint64_t seed) const {
    if (calls) ++*calls;
    std::mt19937_64 g(seed);
    Eigen::VectorXd phi(d);
    for (Eigen::Index r = 0; r < d; ++r) phi(r) = dpb::env::uniform_real(g, -1.0, 1.0);
    return phi;
  }
};
static_assert(dpb::env::environment<counting_env>);

// An environment whose item 5 returns the wrong number of features, item 7 a NaN.
struct faulty_env {
  static constexpr std::string_view name = "faulty";
  bool nan = false;
  Eigen::Index dim() const { return 2; }
  std::string parameters() const { return "-"; }
  Eigen::VectorXd sample_features(std::uint64_t seed) const {
    if (seed == dpb::env::item_seed(1, 5) && !nan) return Eigen::VectorXd::Zero(3);
    if (seed == dpb::env::item_seed(1, 7) && nan) return Eigen::Vector2d(0.0, std::numeric_limits<double>::quiet_NaN());
    return Eigen::VectorXd::Zero(2);
  }
};

// Splitmix64 as a stepping generator (Vigna's reference: state += g; return mix(state)), written
// independently of item_seed's closed form.
struct splitmix64 {
  std::uint64_t state;
  std::uint64_t operator()() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
};

// Bitwise CRC-32 (reflected polynomial 0xEDB88320, initial value and final xor 0xFFFFFFFF), the
// checksum of version 1 of the pool cache, to write such an old file.
std::uint32_t crc32_bitwise(const unsigned char* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

// 64-bit FNV-1a (offset basis 0xcbf29ce484222325, prime 0x100000001b3), the checksum that
// docs/formats/pool-cache.md names, written from its definition rather than with dpb's copy.
std::uint64_t fnv1a64_reference(const unsigned char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  return h;
}

std::uint64_t le(const std::vector<unsigned char>& b, std::size_t at, int width) {
  std::uint64_t v = 0;
  for (int i = 0; i < width; ++i) v |= std::uint64_t{b[at + static_cast<std::size_t>(i)]} << (8 * i);
  return v;
}

}  // namespace

TEST_CASE("item_seed: the (i+1)-th splitmix64 output after hashing the set seed", "[env][store]") {
  // Anchor the reference generator to Vigna's published outputs for seed 1234567.
  splitmix64 check{1234567};
  CHECK(check() == 6457827717110365317ULL);
  CHECK(check() == 3203168211198807973ULL);
  CHECK(check() == 9817491932198370423ULL);

  for (const std::uint64_t set_seed : {std::uint64_t{0}, std::uint64_t{1}, std::uint64_t{Catch::rngSeed()},
                                       std::numeric_limits<std::uint64_t>::max()}) {
    splitmix64 first{set_seed};
    splitmix64 items{first()};
    for (Eigen::Index i = 0; i < 100; ++i) {
      INFO("set seed " << set_seed << ", item " << i);
      CHECK(dpb::env::item_seed(set_seed, i) == items());
    }
  }
  CHECK(dpb::env::item_seed(1, 0) != dpb::env::item_seed(2, 0));
  CHECK_THROWS_WITH(dpb::env::item_seed(1, -1), Contains("dpb::env::item_seed: i = -1 must be >= 0"));
}

TEST_CASE("uniform_real: 53-bit draws, checked bounds", "[env][store]") {
  std::mt19937_64 a(7), b(7);
  for (int k = 0; k < 1000; ++k) {
    const double x = dpb::env::uniform_real(a, 2.0, 5.0);
    const std::uint64_t w = b();
    CHECK(x == 2.0 + 3.0 * (static_cast<double>(w >> 11) / 9007199254740992.0));  // 2⁵³
    CHECK(x >= 2.0);
    CHECK(x < 5.0);
  }
  CHECK_THROWS_WITH(dpb::env::uniform_real(a, 1.0, 1.0), Contains("[lo, hi) = [1, 1) must be finite with lo < hi"));
  CHECK_THROWS_AS(dpb::env::uniform_real(a, 0.0, std::numeric_limits<double>::infinity()), dpb::invalid_argument);
}

TEST_CASE("parallel_for: every index once, for any thread count", "[env][store][parallel]") {
  for (const unsigned threads : {0u, 1u, 2u, 3u, 8u}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{1000}}) {
      std::vector<std::atomic<int>> visits(n);
      dpb::detail::parallel_for(n, threads, [&](std::size_t i) { ++visits[i]; });
      INFO("threads " << threads << ", n " << n);
      CHECK(std::all_of(visits.begin(), visits.end(), [](const auto& v) { return v.load() == 1; }));
    }
  }
  CHECK(dpb::detail::worker_count(1000, 3) == 3);
  CHECK(dpb::detail::worker_count(2, 8) == 2);
  CHECK(dpb::detail::worker_count(1000, 0) >= 1);
}

TEST_CASE("parallel_for: an exception reaches the caller", "[env][store][parallel]") {
  // One thread runs in order, so the first failing index is the one reported.
  auto throwing = [](std::size_t i) {
    if (i == 17 || i == 400) throw std::runtime_error("item " + std::to_string(i));
  };
  CHECK_THROWS_WITH(dpb::detail::parallel_for(1000, 1, throwing), "item 17");
  // With two threads a failure still propagates (which of the two depends on the schedule).
  CHECK_THROWS_AS(dpb::detail::parallel_for(1000, 2, throwing), std::runtime_error);
  // Only one index fails: with any thread count it is the one reported.
  CHECK_THROWS_WITH(dpb::detail::parallel_for(1000, 2,
                                              [](std::size_t i) {
                                                if (i == 999) throw std::runtime_error("last");
                                              }),
                    "last");
}

TEST_CASE("progress_bar: a few plain lines, or a redrawn bar, from many threads", "[env][store][progress]") {
  {
    // Ticked from one thread: exactly the 25 %, 50 %, 75 % lines and the final one.
    std::ostringstream out;
    {
      dpb::detail::progress_bar bar("work", 1000, dpb::detail::progress_style::lines, out);
      CHECK(bar.style() == dpb::detail::progress_style::lines);
      for (int k = 0; k < 1000; ++k) bar.tick();
    }
    const std::string s = out.str();
    INFO(s);
    CHECK(std::count(s.begin(), s.end(), '\n') == 4);
    CHECK_THAT(s, Contains("work: 250/1000 (25%)"));
    CHECK_THAT(s, Contains("work: 500/1000 (50%)"));
    CHECK_THAT(s, Contains("work: 750/1000 (75%)"));
    CHECK_THAT(s, Contains("work: 1000/1000 (100%)"));
  }
  {
    // Ticked from two threads: a line shows the count when it is drawn, which may be past its
    // milestone (and may cover the next one), so there are at most 4 lines, counts increase,
    // and the last line reports everything.
    std::ostringstream out;
    {
      dpb::detail::progress_bar bar("work", 1000, dpb::detail::progress_style::lines, out);
      std::thread t([&] {
        for (int k = 0; k < 500; ++k) bar.tick();
      });
      for (int k = 0; k < 500; ++k) bar.tick();
      t.join();
      CHECK(bar.done() == 1000);
    }
    std::istringstream lines(out.str());
    std::vector<long> counts;
    for (std::string line; std::getline(lines, line);) {
      INFO(line);
      REQUIRE(line.rfind("work: ", 0) == 0);
      counts.push_back(std::stol(line.substr(6)));
    }
    INFO(out.str());
    CHECK(counts.size() >= 1);
    CHECK(counts.size() <= 4);
    CHECK(std::is_sorted(counts.begin(), counts.end()));
    CHECK(counts.back() == 1000);
    CHECK_THAT(out.str(), Contains("work: 1000/1000 (100%)"));
  }
  {
    std::ostringstream out;
    {
      dpb::detail::progress_bar bar("gen", 200, dpb::detail::progress_style::bar, out);
      bar.tick(200);
    }
    const std::string s = out.str();
    INFO(s);
    CHECK(s.front() == '\r');
    CHECK(s.back() == '\n');
    CHECK_THAT(s, Contains("] 100% 200/200"));
    CHECK(std::count(s.begin(), s.end(), '\n') == 1);
  }
  {
    std::ostringstream out;
    {
      dpb::detail::progress_bar bar("quiet", 10, dpb::detail::progress_style::none, out);
      bar.tick(10);
    }
    CHECK(out.str().empty());
  }
  {
    // A non-terminal stream chooses plain lines.
    std::ostringstream out;
    dpb::detail::progress_bar bar("auto", 10, dpb::detail::progress_style::automatic, out);
    CHECK(bar.style() == dpb::detail::progress_style::lines);
  }
}

TEST_CASE("trajectory set: 1 and 2 threads give identical features", "[env][store][parallel]") {
  const dpb::env::driver env;
  const Eigen::Index n = 3000;
  const std::uint64_t seed = Catch::rngSeed();
  const Eigen::MatrixXd one = dpb::env::generate_trajectory_features(env, n, seed, 1, false);
  const Eigen::MatrixXd two = dpb::env::generate_trajectory_features(env, n, seed, 2, false);
  REQUIRE(one.rows() == 4);
  REQUIRE(one.cols() == n);
  CHECK(std::memcmp(one.data(), two.data(), sizeof(double) * static_cast<std::size_t>(one.size())) == 0);
  // Column i is trajectory i regenerated on its own.
  for (const Eigen::Index i : {Eigen::Index{0}, Eigen::Index{1234}, n - 1})
    CHECK(one.col(i) == env.sample_features(dpb::env::item_seed(seed, i)));
}

TEST_CASE("trajectory cache: same seed, same bytes, in the documented layout", "[env][store][cache]") {
  const temp_dir dir;
  const dpb::env::driver env;
  const Eigen::Index n = 500;
  const fs::path a = dir.path / "a" / "driver.bin", b = dir.path / "b.bin";
  const Eigen::MatrixXd fa = dpb::env::trajectory_features(env, n, 11, a, 1, false);
  const Eigen::MatrixXd fb = dpb::env::trajectory_features(env, n, 11, b, 2, false);
  const auto ba = bytes_of(a), bb = bytes_of(b);
  REQUIRE(!ba.empty());
  CHECK(ba == bb);
  CHECK(fa == fb);

  // Layout of docs/formats/pool-cache.md, read back field by field.
  const std::string params = env.parameters();
  std::size_t at = 0;
  CHECK(std::string(ba.begin(), ba.begin() + 8) == "DPBTRAJS");
  at += 8;
  CHECK(le(ba, at, 4) == 2);  // version
  at += 4;
  REQUIRE(le(ba, at, 4) == 6);
  CHECK(std::string(ba.begin() + 12 + 4, ba.begin() + 12 + 4 + 6) == "driver");
  at += 4 + 6;
  REQUIRE(le(ba, at, 4) == params.size());
  CHECK(std::string(ba.begin() + static_cast<long>(at) + 4, ba.begin() + static_cast<long>(at + 4 + params.size())) == params);
  at += 4 + params.size();
  CHECK(le(ba, at, 8) == 11);  // seed
  CHECK(le(ba, at + 8, 8) == 500);  // n
  CHECK(le(ba, at + 16, 8) == 4);  // d
  at += 24;
  REQUIRE(ba.size() == at + 8 * 4 * 500 + 8);
  for (const Eigen::Index i : {Eigen::Index{0}, Eigen::Index{321}})
    for (Eigen::Index r = 0; r < 4; ++r) {
      double x = 0;
      const std::uint64_t bits = le(ba, at + 8 * static_cast<std::size_t>(4 * i + r), 8);
      std::memcpy(&x, &bits, 8);
      CHECK(x == fa(r, i));
    }
  CHECK(le(ba, ba.size() - 8, 8) == fnv1a64_reference(ba.data(), ba.size() - 8));
  // The independent FNV-1a-64 gives the published test vectors (Fowler, Noll, Vo).
  const unsigned char a_letter[] = {'a'}, foobar[] = {'f', 'o', 'o', 'b', 'a', 'r'};
  CHECK(fnv1a64_reference(a_letter, 0) == 0xcbf29ce484222325ULL);
  CHECK(fnv1a64_reference(a_letter, 1) == 0xaf63dc4c8601ec8cULL);
  CHECK(fnv1a64_reference(foobar, 6) == 0x85944171f73967e8ULL);

  // A hit reads the cache and generates nothing.
  std::atomic<long> calls{0};
  counting_env counting;
  counting.calls = &calls;
  const fs::path c = dir.path / "counting.bin";
  const Eigen::MatrixXd first = dpb::env::trajectory_features(counting, 40, 3, c, 2, false);
  CHECK(calls == 40);
  const Eigen::MatrixXd again = dpb::env::trajectory_features(counting, 40, 3, c, 2, false);
  CHECK(calls == 40);
  CHECK(again == first);
  CHECK(dpb::env::read_trajectory_cache(c).key ==
        dpb::env::trajectory_cache_key{"counting", "p1", 3, 40, 3});

  // No path: no file, the same matrix.
  CHECK(dpb::env::trajectory_features(env, n, 11, fs::path{}, 2, false) == fa);
}

TEST_CASE("trajectory cache: corrupt files are rejected and left alone", "[env][store][cache]") {
  const temp_dir dir;
  counting_env env;
  const fs::path file = dir.path / "set.bin";
  dpb::env::trajectory_features(env, 20, 5, file, 1, false);
  const auto good = bytes_of(file);

  auto expect_rejected = [&](const std::vector<unsigned char>& bytes, const std::string& fault) {
    write_bytes(file, bytes);
    INFO("expected fault: " << fault);
    CHECK_THROWS_AS(dpb::env::trajectory_features(env, 20, 5, file, 1, false), dpb::format_error);
    CHECK_THROWS_WITH(dpb::env::trajectory_features(env, 20, 5, file, 1, false), Contains(fault));
    CHECK_THROWS_WITH(dpb::env::read_trajectory_cache(file), Contains(fault));
    CHECK(bytes_of(file) == bytes);  // never overwritten
  };

  auto flipped = good;
  flipped[good.size() - 50] ^= 0x10;  // one bit of a feature value
  expect_rejected(flipped, "checksum");
  auto header = good;
  header[8 + 4 + 4 + 2] ^= 0x01;  // a letter of the env name: the checksum covers the header too
  expect_rejected(header, "checksum");
  expect_rejected(std::vector<unsigned char>(good.begin(), good.end() - 9), "truncated");
  expect_rejected(std::vector<unsigned char>(good.begin(), good.begin() + 30), "truncated");
  expect_rejected(std::vector<unsigned char>(good.begin(), good.begin() + 5), "too short");
  auto longer = good;
  longer.push_back(0);
  expect_rejected(longer, "trailing bytes");
  auto magic = good;
  magic[0] = 'X';
  expect_rejected(magic, "is not a dpb trajectory cache");
  expect_rejected({}, "too short");
}

TEST_CASE("trajectory cache: another version or key is regenerated with a message", "[env][store][cache]") {
  const temp_dir dir;
  std::atomic<long> calls{0};
  counting_env env;
  env.calls = &calls;
  const fs::path file = dir.path / "set.bin";
  const Eigen::MatrixXd original = dpb::env::trajectory_features(env, 20, 5, file, 1, false);
  const auto good = bytes_of(file);

  auto regenerated = [&](const counting_env& e, Eigen::Index n, std::uint64_t seed, const std::string& why) {
    const long before = calls;
    cerr_capture err;
    const Eigen::MatrixXd phi = dpb::env::trajectory_features(e, n, seed, file, 1, false);
    const std::string message = err.text.str();
    INFO("stderr: " << message);
    CHECK_THAT(message, Contains(file.string()));
    CHECK_THAT(message, Contains(why));
    CHECK_THAT(message, Contains("regenerating"));
    CHECK(calls - before == n);
    CHECK(dpb::env::read_trajectory_cache(file).key ==
          dpb::env::trajectory_cache_key{"counting", e.params, seed, static_cast<std::uint64_t>(n),
                                         static_cast<std::uint64_t>(e.d)});
    CHECK(dpb::env::read_trajectory_cache(file).features == phi);
    return phi;
  };

  // Another format version: not readable, but a cache, so it is regenerated.
  auto other_version = good;
  other_version[8] = 3;
  write_bytes(file, other_version);
  CHECK_THROWS_WITH(dpb::env::read_trajectory_cache(file), Contains("has format version 3 but this build reads version 2"));
  CHECK(regenerated(env, 20, 5, "format version 3") == original);
  CHECK(bytes_of(file) == good);

  regenerated(env, 20, 6, "seed = 5 (requested 6)");
  regenerated(env, 30, 6, "n = 20 (requested 30)");
  counting_env other_params = env;
  other_params.params = "p2";
  regenerated(other_params, 30, 6, "parameters \"p1\" (requested \"p2\")");
  counting_env other_dim = other_params;
  other_dim.d = 2;
  regenerated(other_dim, 30, 6, "d = 3 (requested 2)");

  // Another environment's cache under the same name.
  const dpb::env::driver driver;
  cerr_capture err;
  const Eigen::MatrixXd phi = dpb::env::trajectory_features(driver, 30, 6, file, 1, false);
  CHECK_THAT(err.text.str(), Contains("env = counting (requested driver)"));
  CHECK(phi.rows() == 4);
  CHECK(dpb::env::read_trajectory_cache(file).key.env == "driver");
}

TEST_CASE("trajectory store: bad input names the argument", "[env][store][errors]") {
  const dpb::env::driver env;
  CHECK_THROWS_WITH(dpb::env::trajectory_features(env, 0, 1, fs::path{}, 1, false),
                    Contains("dpb::env::trajectory_features: n = 0 must be >= 1"));
  CHECK_THROWS_WITH(dpb::env::generate_trajectory_features(env, -3, 1, 1, false),
                    Contains("dpb::env::generate_trajectory_features: n = -3 must be >= 1"));
  CHECK_THROWS_WITH(dpb::env::make_pair_pool(env, 7, 1, fs::path{}, 1, false),
                    Contains("dpb::env::make_pair_pool: n = 7 must be even and >= 2"));
  CHECK_THROWS_WITH(dpb::env::generate_trajectory_features(faulty_env{}, 10, 1, 2, false),
                    Contains("faulty.sample_features(item_seed(1, 5)) returned 3 features but env.dim() = 2"));
  CHECK_THROWS_WITH(dpb::env::generate_trajectory_features(faulty_env{true}, 10, 1, 2, false),
                    Contains("faulty.sample_features(item_seed(1, 7))(1) = nan must be finite"));
  CHECK_THROWS_WITH(dpb::env::write_trajectory_cache("x.bin", {"e", "p", 1, 2, 3}, Eigen::MatrixXd::Zero(3, 3)),
                    Contains("features is 3x3 but key says d = 3, n = 2"));
}

TEST_CASE("make_pair_pool: pair i is trajectory i against i + n/2", "[env][store]") {
  const dpb::env::driver env;
  const auto pool = dpb::env::make_pair_pool(env, 200, 9, fs::path{}, 2, false);
  REQUIRE(pool.size() == 100);
  REQUIRE(pool.dim() == 4);
  for (const Eigen::Index j : {Eigen::Index{0}, Eigen::Index{57}, Eigen::Index{99}}) {
    const Eigen::VectorXd expected = env.sample_features(dpb::env::item_seed(9, j)) -
                                     env.sample_features(dpb::env::item_seed(9, j + 100));
    CHECK(pool.candidates().col(j) == expected);
    CHECK(pool.pair(j) == dpb::trajectory_pair{j, j + 100});
  }
}

TEST_CASE("trajectory_cache_name: differs with every part of the key", "[env][store]") {
  const dpb::env::driver env;
  const std::string name = dpb::env::trajectory_cache_name(env, 40000, 1);
  CHECK_THAT(name, Catch::Matchers::StartsWith("driver-n40000-seed1-"));
  CHECK_THAT(name, Catch::Matchers::EndsWith(".bin"));
  CHECK(name.size() == std::string("driver-n40000-seed1-").size() + 8 + 4);
  counting_env a, b;
  b.params = "p2";
  CHECK(dpb::env::trajectory_cache_name(a, 10, 1) != dpb::env::trajectory_cache_name(b, 10, 1));
  CHECK(dpb::env::trajectory_cache_name(a, 10, 1) != dpb::env::trajectory_cache_name(a, 10, 2));
}

namespace {

// A pool cache file of format version 1 as that version wrote it: the layout of version 2 with
// version = 1 and a 4-byte CRC-32 trailer instead of the 8-byte FNV-1a-64.
std::vector<unsigned char> version1_cache(const dpb::env::trajectory_cache_key& key, const Eigen::MatrixXd& phi) {
  std::vector<unsigned char> b;
  auto put = [&](std::uint64_t v, int width) {
    for (int i = 0; i < width; ++i) b.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  b.insert(b.end(), {'D', 'P', 'B', 'T', 'R', 'A', 'J', 'S'});
  put(1, 4);
  put(key.env.size(), 4);
  b.insert(b.end(), key.env.begin(), key.env.end());
  put(key.parameters.size(), 4);
  b.insert(b.end(), key.parameters.begin(), key.parameters.end());
  put(key.seed, 8);
  put(key.n, 8);
  put(key.d, 8);
  for (Eigen::Index k = 0; k < phi.size(); ++k) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, phi.data() + k, 8);
    put(bits, 8);
  }
  put(crc32_bitwise(b.data(), b.size()), 4);
  return b;
}

}  // namespace

TEST_CASE("pool cache: a version-1 file (CRC-32) is refused as another version and regenerated",
          "[env][store][cache]") {
  // The independent CRC-32 has the standard check value: "123456789" → 0xCBF43926.
  const unsigned char digits[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  REQUIRE(crc32_bitwise(digits, 9) == 0xCBF43926u);

  const temp_dir dir;
  std::atomic<long> calls{0};
  counting_env env;
  env.calls = &calls;
  const fs::path file = dir.path / "old.bin";
  // The old file holds zeros under the right key, so a reader that took it for a current cache
  // would return zeros instead of the generated set.
  write_bytes(file, version1_cache({"counting", "p1", 5, 20, 3}, Eigen::MatrixXd::Zero(3, 20)));
  CHECK_THROWS_AS(dpb::env::read_trajectory_cache(file), dpb::format_error);
  CHECK_THROWS_WITH(dpb::env::read_trajectory_cache(file), Contains("has format version 1 but this build reads version 2"));

  cerr_capture err;
  const Eigen::MatrixXd phi = dpb::env::trajectory_features(env, 20, 5, file, 1, false);
  CHECK_THAT(err.text.str(), Contains("was made for format version 1 (this build writes 2); regenerating it"));
  CHECK(calls == 20);
  CHECK(phi == dpb::env::generate_trajectory_features(env, 20, 5, 1, false));
  CHECK(le(bytes_of(file), 8, 4) == 2);
  CHECK(dpb::env::read_trajectory_cache(file).features == phi);
}

TEST_CASE("pool cache: the features read back are the generated ones, bit for bit", "[env][store][cache]") {
  const temp_dir dir;
  const dpb::env::driver env;
  const Eigen::Index n = 1000;
  const std::uint64_t seed = Catch::rngSeed();
  const Eigen::MatrixXd generated = dpb::env::generate_trajectory_features(env, n, seed, 1, false);
  const fs::path file = dir.path / dpb::env::trajectory_cache_name(env, n, seed);
  const auto bytes = [](const Eigen::MatrixXd& m) {
    return std::vector<unsigned char>(reinterpret_cast<const unsigned char*>(m.data()),
                                      reinterpret_cast<const unsigned char*>(m.data() + m.size()));
  };
  const Eigen::MatrixXd written = dpb::env::trajectory_features(env, n, seed, file, 2, false);
  const Eigen::MatrixXd read = dpb::env::trajectory_features(env, n, seed, file, 2, false);
  CHECK(bytes(written) == bytes(generated));
  CHECK(bytes(read) == bytes(generated));

  // Every finite bit pattern survives the format, -0 and subnormals included.
  Eigen::MatrixXd odd(2, 4);
  odd << -0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
      -std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::lowest(), 1.0 / 3.0,
      std::numeric_limits<double>::epsilon(), 0.0;
  const fs::path odd_file = dir.path / "odd.bin";
  dpb::env::write_trajectory_cache(odd_file, {"odd", "", 0, 4, 2}, odd);
  CHECK(bytes(dpb::env::read_trajectory_cache(odd_file).features) == bytes(odd));
  // A feature that is not finite is never written, and refused when read under a valid checksum.
  Eigen::MatrixXd bad = odd;
  const std::uint64_t payload = 0x7ff8dead0000beefULL;  // a NaN
  std::memcpy(bad.data() + 7, &payload, 8);
  CHECK_THROWS_AS(dpb::env::write_trajectory_cache(dir.path / "nan.bin", {"odd", "", 0, 4, 2}, bad),
                  dpb::invalid_argument);
  {
    const std::vector<unsigned char> raw = bytes_of(odd_file);
    std::string file_bytes(raw.begin(), raw.end());
    std::memcpy(file_bytes.data() + file_bytes.size() - 16, &payload, 8);  // the last feature
    file_bytes.resize(file_bytes.size() - 8);
    dpb::io::detail::put_le(file_bytes, dpb::detail::fnv1a64(file_bytes), 8);
    write_bytes(dir.path / "nan.bin", std::vector<unsigned char>(file_bytes.begin(), file_bytes.end()));
  }
  CHECK_THROWS_WITH(dpb::env::read_trajectory_cache(dir.path / "nan.bin"), Contains("not finite"));
  fs::remove(dir.path / "nan.bin");
  // The write left no temporary beside the files.
  CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 2);
}

TEST_CASE("pool cache: a refusal of the file system is a filesystem_error with the path", "[env][store][cache]") {
  const temp_dir dir;
  const fs::path blocker = dir.path / "blocker";
  write_bytes(blocker, {'x'});  // a regular file where the cache's directory should be
  const fs::path file = blocker / "set.bin";
  counting_env env;
  try {
    dpb::env::write_trajectory_cache(file, {"counting", "p1", 5, 2, 3}, Eigen::MatrixXd::Zero(3, 2));
    FAIL("no exception");
  } catch (const fs::filesystem_error& e) {
    INFO(e.what());
    CHECK(e.path1() == blocker);
    CHECK(e.code() != std::error_code{});
    CHECK_THAT(e.what(), Contains("dpb::io::write_trajectory_cache"));
  }
  CHECK_THROWS_AS(dpb::env::trajectory_features(env, 2, 5, file, 1, false), fs::filesystem_error);
  // A name the file system cannot hold (longer than NAME_MAX): the open of the file fails.
  try {
    dpb::env::write_trajectory_cache(dir.path / (std::string(300, 'a') + ".bin"), {"counting", "p1", 5, 2, 3},
                                     Eigen::MatrixXd::Zero(3, 2));
    FAIL("no exception");
  } catch (const fs::filesystem_error& e) {
    INFO(e.what());
    CHECK(e.path1().parent_path() == dir.path);
    CHECK(e.code() == std::errc::filename_too_long);
  }
  CHECK(bytes_of(blocker) == std::vector<unsigned char>{'x'});
  // A directory where the cache file should be: it exists but cannot be read as a file.
  const fs::path directory = dir.path / "a directory";
  fs::create_directories(directory);
  try {
    dpb::env::trajectory_features(env, 2, 5, directory, 1, false);
    FAIL("no exception");
  } catch (const fs::filesystem_error& e) {
    INFO(e.what());
    CHECK(e.path1() == directory);
    CHECK(e.code() == std::errc::is_a_directory);
  }
}

TEST_CASE("trajectory_cache_name: the hash is the high half of FNV-1a-64 of the parameters", "[env][store]") {
  counting_env env;
  env.params = "some parameters, v1";
  const std::uint64_t h = fnv1a64_reference(reinterpret_cast<const unsigned char*>(env.params.data()), env.params.size());
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(h >> 32));
  CHECK(dpb::env::trajectory_cache_name(env, 10, 7) == std::string("counting-n10-seed7-") + hex + ".bin");
}
