// Tests of include/dpb/io/pool_file.hpp: pools from .csv, .npy and .npz files. The .npz fixtures
// are written three ways: by dpb::io::write_pool_file, by libzip directly from .npy bytes laid out
// here from NumPy's format specification, and (when /usr/bin/python3 has NumPy) by numpy.savez and
// numpy.savez_compressed in the layout of the published code's ctrl_samples/*_features.npz.

#include <dpb/io/pool_file.hpp>

#include "scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <zip.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using dpb::io::pool_file_options;
using dpb::io::pool_layout;
using dpb::io::read_pool_file;
using dpb::io::write_pool_file;

/// This test's scratch directories.
struct scratch_dir : dpb_test::scratch_dir {
  scratch_dir() : dpb_test::scratch_dir("dpb_pool_file_") {}
};

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Whether x and y have the same shape and every element the same bits (so −0 ≠ 0 here).
bool same_bits(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  return x.rows() == y.rows() && x.cols() == y.cols() &&
         std::memcmp(x.data(), y.data(), static_cast<std::size_t>(x.size()) * sizeof(double)) == 0;
}

/// Φ (d×n) with the values a text or binary format could lose: −0, the smallest subnormal, the
/// largest and the most negative double, 0.1, 1/3, then normal draws spread over 40 decades.
Eigen::MatrixXd awkward_features(Eigen::Index d, Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> decade(-20, 20);
  Eigen::MatrixXd phi(d, n);
  for (auto& x : phi.reshaped()) x = normal(rng) * std::pow(10.0, decade(rng));
  const double specials[] = {-0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(), 0.1, 1.0 / 3.0};
  for (std::size_t k = 0; k < std::size(specials) && static_cast<Eigen::Index>(k) < phi.size(); ++k)
    phi.reshaped()(static_cast<Eigen::Index>(k)) = specials[k];
  return phi;
}

/// K pairs (a ≠ b) drawn from n trajectories.
std::vector<dpb::trajectory_pair> random_pairs(Eigen::Index n, std::size_t k, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<Eigen::Index> index(0, n - 1);
  std::vector<dpb::trajectory_pair> pairs;
  while (pairs.size() < k) {
    const Eigen::Index a = index(rng), b = index(rng);
    if (a != b) pairs.push_back({a, b});
  }
  return pairs;
}

void check_same_pool(const dpb::pair_pool& read, const dpb::pair_pool& expected) {
  CHECK(same_bits(read.features(), expected.features()));
  CHECK(read.pairs() == expected.pairs());
  CHECK(same_bits(read.candidates(), expected.candidates()));
}

/// The message of the exception of type E that `f` throws (a test failure if it throws nothing).
template <class E, class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  FAIL("nothing was thrown");
  return {};
}

std::string read_refusal(const fs::path& file, const pool_file_options& options = {}) {
  return refusal<dpb::io::trajectory_features_error>([&] { (void)read_pool_file(file, options); });
}

void put_le(std::string& out, std::uint64_t v, int width) {
  for (int b = 0; b < width; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xff));
}

/// A version 1.0 .npy file as the NumPy format specification lays it out (the magic, the version,
/// the 2-byte header length, the dict padded with spaces and ended by '\n' to a multiple of 64
/// bytes, the data), written here independently of dpb's writer.
std::string npy(const std::string& descr, const std::string& shape, const std::string& data) {
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  while ((10 + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::string out = "\x93NUMPY";
  out.push_back('\x01');
  out.push_back('\0');
  put_le(out, header.size(), 2);
  return out + header + data;
}

/// Φ (d×N) as the (N, d) '<f8' C-order data of a .npy: row j is trajectory j.
std::string rows_f8(const Eigen::MatrixXd& phi) {
  std::string data;
  for (Eigen::Index j = 0; j < phi.cols(); ++j)
    for (Eigen::Index i = 0; i < phi.rows(); ++i) put_le(data, std::bit_cast<std::uint64_t>(phi(i, j)), 8);
  return data;
}

std::string shape_text(Eigen::Index rows, Eigen::Index cols) {
  return "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")";
}

/// An .npz written with libzip directly: each (name, bytes) member stored or deflated.
void write_zip(const fs::path& file, const std::vector<std::pair<std::string, std::string>>& members,
               zip_int32_t method) {
  int error = 0;
  zip_t* archive = zip_open(file.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &error);
  REQUIRE(archive != nullptr);
  for (const auto& [name, bytes] : members) {
    zip_source_t* source = zip_source_buffer(archive, bytes.data(), bytes.size(), 0);
    REQUIRE(source != nullptr);
    const zip_int64_t index = zip_file_add(archive, name.c_str(), source, 0);
    REQUIRE(index >= 0);
    REQUIRE(zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), method, 0) == 0);
  }
  REQUIRE(zip_close(archive) == 0);
}

/// The compression method of each member of a zip archive, as libzip reads them.
std::vector<int> compression_methods(const fs::path& file) {
  int error = 0;
  zip_t* archive = zip_open(file.c_str(), ZIP_RDONLY, &error);
  REQUIRE(archive != nullptr);
  std::vector<int> methods;
  for (zip_int64_t i = 0; i < zip_get_num_entries(archive, 0); ++i) {
    zip_stat_t stat;
    zip_stat_init(&stat);
    REQUIRE(zip_stat_index(archive, static_cast<zip_uint64_t>(i), 0, &stat) == 0);
    methods.push_back(stat.comp_method);
  }
  zip_discard(archive);
  return methods;
}

/// The offset of the first member's data in a zip archive (after its local header).
std::size_t first_member_data(const std::string& zip) {
  REQUIRE(zip.size() > 30);
  REQUIRE(zip.compare(0, 4, "PK\x03\x04") == 0);
  const auto le16 = [&](std::size_t at) {
    return static_cast<std::size_t>(static_cast<unsigned char>(zip[at])) |
           static_cast<std::size_t>(static_cast<unsigned char>(zip[at + 1])) << 8;
  };
  return 30 + le16(26) + le16(28);
}

bool have_numpy() { return std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") == 0; }

}  // namespace

TEST_CASE("pool files: round trips through .csv, .npy and .npz are bit-identical", "[io][pool_file]") {
  const scratch_dir scratch;
  const dpb::pair_pool pool = dpb::pair_pool::halves(awkward_features(4, 40, Catch::rngSeed()));
  for (const char* name : {"pool.csv", "pool.npy", "pool.npz", "POOL.NPZ"}) {
    INFO(name);
    pool_file_options options;
    options.compress = std::string(name) == "POOL.NPZ";
    write_pool_file(scratch.dir / name, pool, options);
    check_same_pool(read_pool_file(scratch.dir / name, options), pool);
    // The written file is also an ordinary trajectory-feature file or numpy archive.
    if (std::string(name) != "pool.npz" && std::string(name) != "POOL.NPZ")
      CHECK(same_bits(dpb::io::read_trajectory_features(scratch.dir / name), pool.features()));
  }
  // Stored members hold the .npy bytes as they are; options.compress deflates them.
  const std::string stored = slurp(scratch.dir / "pool.npz");
  CHECK(stored.find(dpb::io::detail::features_npy_bytes(pool.features())) != std::string::npos);
  CHECK(compression_methods(scratch.dir / "pool.npz") == std::vector<int>{ZIP_CM_STORE});
  CHECK(compression_methods(scratch.dir / "POOL.NPZ") == std::vector<int>{ZIP_CM_DEFLATE});
  // Equal pools give equal archives: the timestamps are fixed.
  write_pool_file(scratch.dir / "again.npz", pool);
  CHECK(slurp(scratch.dir / "again.npz") == stored);

  // CSV names are written as the header and read back.
  pool_file_options named;
  named.names = {"lane", "speed", "heading", "collision"};
  write_pool_file(scratch.dir / "named.csv", pool, named);
  CHECK(dpb::io::read_trajectory_feature_names(scratch.dir / "named.csv") == named.names);
  check_same_pool(read_pool_file(scratch.dir / "named.csv"), pool);
}

TEST_CASE("pool files: explicit pairs round trip through a pairs file and an .npz array", "[io][pool_file]") {
  const scratch_dir scratch;
  const Eigen::MatrixXd phi = awkward_features(3, 25, Catch::rngSeed());
  const dpb::pair_pool pool(phi, random_pairs(25, 60, Catch::rngSeed() + 1));

  pool_file_options in_archive;
  in_archive.layout = pool_layout::pairs;
  write_pool_file(scratch.dir / "pool.npz", pool, in_archive);
  check_same_pool(read_pool_file(scratch.dir / "pool.npz", in_archive), pool);
  CHECK(dpb::io::npz_arrays(scratch.dir / "pool.npz") == std::vector<std::string>{"features", "pairs"});
  // Other array names, deflated.
  pool_file_options renamed = in_archive;
  renamed.array = "phi";
  renamed.pairs_array = "queries";
  renamed.compress = true;
  write_pool_file(scratch.dir / "renamed.npz", pool, renamed);
  check_same_pool(read_pool_file(scratch.dir / "renamed.npz", renamed), pool);

  for (const auto& [features_name, pairs_name] :
       std::vector<std::pair<std::string, std::string>>{{"set.npy", "pairs.csv"}, {"set.csv", "pairs.npy"},
                                                         {"set.npz", "pairs.csv"}}) {
    INFO(features_name << " + " << pairs_name);
    pool_file_options options;
    options.layout = pool_layout::pairs;
    options.pairs_file = scratch.dir / pairs_name;
    write_pool_file(scratch.dir / features_name, pool, options);
    check_same_pool(read_pool_file(scratch.dir / features_name, options), pool);
  }
  // The pairs CSV is `a,b` and one pair per line, 0-based.
  const std::string text = slurp(scratch.dir / "pairs.csv");
  CHECK(text.starts_with("a,b\n" + std::to_string(pool.pairs()[0].a) + "," + std::to_string(pool.pairs()[0].b) +
                         "\n"));

  // A halves pool written with layout pairs reads back the same either way.
  const dpb::pair_pool halves = dpb::pair_pool::halves(phi.leftCols(24));
  write_pool_file(scratch.dir / "halves.npz", halves, in_archive);
  check_same_pool(read_pool_file(scratch.dir / "halves.npz", in_archive), halves);
  check_same_pool(read_pool_file(scratch.dir / "halves.npz"), halves);
}

TEST_CASE("pool files: an .npz in the published layout, zipped by libzip, gives the halves pool", "[io][pool_file]") {
  const scratch_dir scratch;
  // ctrl_samples/*_features.npz: one member features.npy, float64, shape (N, d), row i paired
  // with row i + N/2 (algorithms/PBL_algorithm.py and simulation_utils.py of the published code).
  const Eigen::MatrixXd phi = awkward_features(4, 30, Catch::rngSeed());
  const std::string features = npy("<f8", shape_text(30, 4), rows_f8(phi));
  const std::string other = npy("<f8", "(2, 3)", std::string(48, '\0'));
  const dpb::pair_pool expected = dpb::pair_pool::halves(phi);
  for (const zip_int32_t method : {ZIP_CM_STORE, ZIP_CM_DEFLATE}) {
    INFO("compression method " << method);
    const fs::path file = scratch.dir / "driver_features.npz";
    write_zip(file, {{"features.npy", features}}, method);
    const dpb::pair_pool pool = read_pool_file(file);
    check_same_pool(pool, expected);
    REQUIRE(pool.size() == 15);
    CHECK(pool.pairs()[0] == dpb::trajectory_pair{0, 15});
    CHECK(pool.pairs()[14] == dpb::trajectory_pair{14, 29});
    // Candidate i is row i minus row i + N/2, as the published psi_set = features[:N/2] - features[N/2:].
    for (Eigen::Index i = 0; i < 15; ++i) CHECK(same_bits(pool.candidates().col(i), phi.col(i) - phi.col(i + 15)));

    // Other members are left alone; the array is chosen by name, with or without ".npy".
    const fs::path mixed = scratch.dir / "mixed.npz";
    write_zip(mixed, {{"inputs_set.npy", other}, {"phi.npy", features}}, method);
    pool_file_options options;
    options.array = "phi";
    check_same_pool(read_pool_file(mixed, options), expected);
    options.array = "phi.npy";
    check_same_pool(read_pool_file(mixed, options), expected);
    CHECK(dpb::io::npz_arrays(mixed) == std::vector<std::string>{"inputs_set", "phi"});
  }
  // Options by name (designated initializers, warning-free under -Wextra); d is checked when asked
  // for: the published pools have d = 4.
  CHECK(read_pool_file(scratch.dir / "driver_features.npz", {.dim = 4}).dim() == 4);
  CHECK(read_pool_file(scratch.dir / "mixed.npz", {.array = "phi", .layout = pool_layout::halves, .dim = 4}).size() ==
        15);
}

TEST_CASE("pool files: numpy.savez and numpy.savez_compressed archives in the published layout",
          "[io][pool_file][numpy]") {
  if (!have_numpy()) {
    WARN("skipped: /usr/bin/python3 with numpy is not available");
    return;
  }
  const scratch_dir scratch;
  const Eigen::Index d = 4, n = 40;
  const Eigen::MatrixXd phi = awkward_features(d, n, Catch::rngSeed());
  const dpb::pair_pool expected = dpb::pair_pool::halves(phi);
  const std::vector<dpb::trajectory_pair> listed{{0, 5}, {7, 2}, {39, 38}};
  // Files dpb writes, which NumPy must read back exactly.
  write_pool_file(scratch.dir / "dpb.npz", expected);
  pool_file_options compressed;
  compressed.compress = true;
  write_pool_file(scratch.dir / "dpb_compressed.npz", expected, compressed);
  pool_file_options with_pairs;
  with_pairs.layout = pool_layout::pairs;
  write_pool_file(scratch.dir / "dpb_pairs.npz", dpb::pair_pool(phi, listed), with_pairs);
  write_pool_file(scratch.dir / "dpb.npy", expected);

  // The values travel to Python as hexadecimal floats, which float.fromhex reads exactly.
  std::string rows = "[";
  for (Eigen::Index j = 0; j < n; ++j) {
    rows += "[";
    for (Eigen::Index i = 0; i < d; ++i) {  // appends, not "'" + ...: GCC 12 warns falsely (-Wrestrict, bug 105329)
      rows += '\'';
      rows += dpb::detail::hex_float(phi(i, j));
      rows += "',";
    }
    rows += "],";
  }
  rows += "]";
  const std::string dir = scratch.dir.string();
  const std::string script =
      "import numpy as np\n"
      "d = '" + dir + "'\n"
      "a = np.array([[float.fromhex(x) for x in row] for row in " + rows + "])\n"
      "assert a.shape == (40, 4) and a.dtype == np.float64\n"
      "np.savez(d + '/published.npz', features=a)\n"
      "np.savez_compressed(d + '/compressed.npz', features=a)\n"
      "np.savez(d + '/positional.npz', a)\n"
      "np.savez(d + '/with_pairs.npz', features=a, pairs=np.array([[0, 5], [7, 2], [39, 38]], dtype=np.int32))\n"
      "n = len(a) // 2\n"
      "np.save(d + '/psi.npy', a[:n] - a[n:])\n"  // the published driver.npz's psi_set
      "same = lambda x, y: x.dtype == y.dtype and x.shape == y.shape and (x.view(np.uint64) == y.view(np.uint64)).all()\n"
      "for name in ['dpb.npz', 'dpb_compressed.npz', 'dpb_pairs.npz']:\n"
      "    z = np.load(d + '/' + name)\n"
      "    assert same(z['features'], a), name\n"
      "assert list(np.load(d + '/dpb.npz').keys()) == ['features']\n"
      "p = np.load(d + '/dpb_pairs.npz')['pairs']\n"
      "assert p.dtype == np.int64 and p.tolist() == [[0, 5], [7, 2], [39, 38]], p\n"
      "assert same(np.load(d + '/dpb.npy'), a)\n"
      "np.save(d + '/numpy.npy', a)\n"
      "assert open(d + '/numpy.npy', 'rb').read() == open(d + '/dpb.npy', 'rb').read()\n";
  const fs::path py = scratch.write("savez.py", script);
  REQUIRE(std::system(("/usr/bin/python3 " + py.string()).c_str()) == 0);

  check_same_pool(read_pool_file(scratch.dir / "published.npz"), expected);
  check_same_pool(read_pool_file(scratch.dir / "compressed.npz"), expected);
  pool_file_options positional;
  positional.array = "arr_0";  // numpy.savez's name for an unnamed array
  check_same_pool(read_pool_file(scratch.dir / "positional.npz", positional), expected);
  check_same_pool(read_pool_file(scratch.dir / "with_pairs.npz", with_pairs), dpb::pair_pool(phi, listed));
  // dpb's candidates are exactly NumPy's features[:N/2] - features[N/2:].
  CHECK(same_bits(dpb::io::read_trajectory_features(scratch.dir / "psi.npy"), expected.candidates()));
}

TEST_CASE("pool files: layout halves needs an even number of trajectories", "[io][pool_file][errors]") {
  const scratch_dir scratch;
  const Eigen::MatrixXd phi = awkward_features(2, 7, 1);
  const fs::path npz = scratch.dir / "odd.npz";
  write_zip(npz, {{"features.npy", npy("<f8", shape_text(7, 2), rows_f8(phi))}}, ZIP_CM_STORE);
  CHECK_THROWS_AS(read_pool_file(npz), dpb::io::trajectory_features_error);
  CHECK_THROWS_WITH(read_pool_file(npz), Contains(npz.string() + ", array \"features\"") &&
                                             Contains("holds N = 7 trajectories (rows)") &&
                                             Contains("layout \"halves\"") && Contains("even N >= 2"));
  dpb::io::write_trajectory_features(scratch.dir / "one.csv", phi.leftCols(1));
  CHECK_THAT(read_refusal(scratch.dir / "one.csv"),
             Contains((scratch.dir / "one.csv").string()) && Contains("holds N = 1 trajectories"));
}

TEST_CASE("pool files: a wrong dimension names the file and the array", "[io][pool_file][errors]") {
  const scratch_dir scratch;
  const dpb::pair_pool pool = dpb::pair_pool::halves(awkward_features(3, 8, 2));
  write_pool_file(scratch.dir / "p.npz", pool);
  write_pool_file(scratch.dir / "p.csv", pool);
  pool_file_options four;
  four.dim = 4;
  CHECK_THROWS_AS(read_pool_file(scratch.dir / "p.npz", four), dpb::invalid_argument);
  CHECK_THAT(read_refusal(scratch.dir / "p.npz", four),
             Contains((scratch.dir / "p.npz").string() + ", array \"features\"") &&
                 Contains("holds d = 3 features per trajectory (columns) but d = 4 are expected"));
  CHECK_THAT(read_refusal(scratch.dir / "p.csv", four),
             Contains((scratch.dir / "p.csv").string()) && Contains("d = 3") && Contains("d = 4"));
}

TEST_CASE("pool files: a missing array names the file, the array and the arrays there are",
          "[io][pool_file][errors]") {
  const scratch_dir scratch;
  const Eigen::MatrixXd phi = awkward_features(2, 4, 3);
  const fs::path file = scratch.dir / "driver.npz";
  write_zip(file, {{"inputs_set.npy", npy("<f8", shape_text(4, 2), rows_f8(phi))},
                   {"psi_set.npy", npy("<f8", shape_text(4, 2), rows_f8(phi))}},
            ZIP_CM_STORE);
  CHECK_THROWS_AS(read_pool_file(file), dpb::io::trajectory_features_error);
  CHECK_THROWS_WITH(read_pool_file(file), Contains(file.string()) && Contains("has no array \"features\"") &&
                                              Contains("its arrays: \"inputs_set\", \"psi_set\""));
  pool_file_options pairs;
  pairs.array = "psi_set";
  pairs.layout = pool_layout::pairs;
  CHECK_THAT(read_refusal(file, pairs), Contains(file.string()) && Contains("has no array \"pairs\""));
  pairs.pairs_array = "psi_set";
  CHECK_THAT(read_refusal(file, pairs), Contains("the pairs array and the features array are both \"psi_set\""));
  pool_file_options empty;
  empty.array = "";
  CHECK_THAT(read_refusal(file, empty), Contains(file.string()) && Contains("the array name is empty"));

  // An archive without members: its end-of-central-directory record alone.
  const fs::path nothing = scratch.write("nothing.npz", std::string("PK\x05\x06", 4) + std::string(18, '\0'));
  CHECK_THAT(read_refusal(nothing), Contains(nothing.string()) && Contains("it holds no arrays"));
}

TEST_CASE("pool files: a damaged, truncated or non-zip .npz is refused", "[io][pool_file][errors]") {
  const scratch_dir scratch;
  const dpb::pair_pool pool = dpb::pair_pool::halves(awkward_features(4, 20, 4));
  write_pool_file(scratch.dir / "stored.npz", pool);
  pool_file_options deflate;
  deflate.compress = true;
  write_pool_file(scratch.dir / "deflated.npz", pool, deflate);
  const std::string stored = slurp(scratch.dir / "stored.npz");
  const std::string deflated = slurp(scratch.dir / "deflated.npz");

  const fs::path empty = scratch.write("empty.npz", "");
  CHECK_THAT(read_refusal(empty), Contains(empty.string()) && Contains("is empty (0 bytes)"));
  const fs::path text = scratch.write("text.npz", "x,y\n1,2\n3,4\n");
  CHECK_THAT(read_refusal(text), Contains(text.string()) && Contains("is not a readable .npz (zip) archive") &&
                                     Contains("Not a zip archive"));
  const fs::path npy = scratch.write("features.npz", dpb::io::detail::features_npy_bytes(pool.features()));
  CHECK_THAT(read_refusal(npy), Contains(npy.string()) && Contains("is not a readable .npz (zip) archive"));
  const fs::path truncated = scratch.write("truncated.npz", stored.substr(0, stored.size() - 10));
  CHECK_THAT(read_refusal(truncated), Contains(truncated.string()) && Contains("is not a readable .npz (zip) archive"));
  const fs::path head = scratch.write("head.npz", stored.substr(0, stored.size() / 2));
  CHECK_THAT(read_refusal(head), Contains(head.string()) && Contains("is not a readable .npz (zip) archive"));

  // A flipped bit in a stored member's data: the .npy still parses, the CRC does not match.
  std::string flipped = stored;
  flipped[first_member_data(stored) + 200] ^= 0x10;
  const fs::path crc = scratch.write("crc.npz", flipped);
  CHECK_THAT(read_refusal(crc), Contains(crc.string() + ", array \"features\"") &&
                                    Contains("cannot be read from the archive") && Contains("CRC"));
  // A damaged deflate stream.
  std::string broken = deflated;
  for (std::size_t k = 0; k < 8; ++k) broken[first_member_data(deflated) + 20 + k] ^= 0x5a;
  const fs::path inflate = scratch.write("inflate.npz", broken);
  CHECK_THAT(read_refusal(inflate), Contains(inflate.string() + ", array \"features\"") &&
                                        Contains("cannot be read from the archive"));
  // A member that is no .npy.
  const fs::path not_npy = scratch.dir / "not_npy.npz";
  write_zip(not_npy, {{"features.npy", "hello"}}, ZIP_CM_STORE);
  CHECK_THAT(read_refusal(not_npy), Contains(not_npy.string() + ", array \"features\"") && Contains("not a .npy file"));
  // A truncated .npy member.
  const std::string member = dpb::io::detail::features_npy_bytes(pool.features());
  const fs::path short_member = scratch.dir / "short_member.npz";
  write_zip(short_member, {{"features.npy", member.substr(0, member.size() - 8)}}, ZIP_CM_DEFLATE);
  CHECK_THAT(read_refusal(short_member),
             Contains(short_member.string() + ", array \"features\"") && Contains("(truncated)"));

  const fs::path missing = scratch.dir / "missing.npz";
  CHECK_THAT(read_refusal(missing), Contains(missing.string()) && Contains("cannot be read"));
  CHECK_THAT(refusal<dpb::io::trajectory_features_error>([&] { (void)dpb::io::npz_arrays(text); }),
             Contains("dpb::io::npz_arrays") && Contains(text.string()));
}

TEST_CASE("pool files: NaN and infinities name the file, the array and the row", "[io][pool_file][errors]") {
  const scratch_dir scratch;
  Eigen::MatrixXd phi = awkward_features(3, 6, 5);
  phi(1, 4) = std::numeric_limits<double>::quiet_NaN();  // trajectory 5 (row 5 of the file), feature 2
  const fs::path nan = scratch.dir / "nan.npz";
  write_zip(nan, {{"features.npy", npy("<f8", shape_text(6, 3), rows_f8(phi))}}, ZIP_CM_DEFLATE);
  CHECK_THAT(read_refusal(nan), Contains(nan.string() + ", array \"features\"") &&
                                    Contains("row 5, column 2 (\"f2\") is nan"));
  phi(1, 4) = 0;
  phi(2, 0) = -std::numeric_limits<double>::infinity();
  const fs::path inf = scratch.dir / "inf.npz";
  write_zip(inf, {{"features.npy", npy("<f8", shape_text(6, 3), rows_f8(phi))}}, ZIP_CM_STORE);
  CHECK_THAT(read_refusal(inf), Contains(inf.string() + ", array \"features\"") &&
                                    Contains("row 1, column 3 (\"f3\") is -inf"));
  const fs::path csv = scratch.write("nan.csv", "x,y\n1,2\n3,nan\n");
  CHECK_THAT(read_refusal(csv), Contains(csv.string()) && Contains("row 2 (line 3), column 2 (\"y\")") &&
                                    Contains("not finite"));
}

TEST_CASE("pool files: ragged CSV rows and other dtypes name the file and the row", "[io][pool_file][errors]") {
  const scratch_dir scratch;
  const fs::path ragged = scratch.write("ragged.csv", "a,b,c\n1,2,3\n4,5\n6,7,8\n9,10,11\n");
  CHECK_THAT(read_refusal(ragged), Contains(ragged.string()) && Contains("row 2 (line 3) has 2 cells") &&
                                       Contains("column 3 (\"c\") is missing"));
  const fs::path long_row = scratch.write("long.csv", "a,b\n1,2\n3,4,5\n");
  CHECK_THAT(read_refusal(long_row), Contains(long_row.string()) && Contains("row 2 (line 3) has 3 cells"));
  // An .npz array of integers or of one dimension is no trajectory set.
  const fs::path ints = scratch.dir / "ints.npz";
  write_zip(ints, {{"features.npy", npy("<i8", "(2, 1)", std::string(16, '\0'))}}, ZIP_CM_STORE);
  CHECK_THAT(read_refusal(ints), Contains(ints.string() + ", array \"features\"") && Contains("dtype '<i8'"));
  const fs::path flat = scratch.dir / "flat.npz";
  write_zip(flat, {{"features.npy", npy("<f8", "(2,)", std::string(16, '\0'))}}, ZIP_CM_STORE);
  CHECK_THAT(read_refusal(flat), Contains(flat.string() + ", array \"features\"") && Contains("has ndim 1"));
  const fs::path other = scratch.write("pool.txt", "a\n1\n2\n");
  CHECK_THAT(read_refusal(other),
             Contains(other.string()) && Contains("has extension \".txt\"; a pool file must be .csv, .npy or .npz"));
}

TEST_CASE("pool files: bad pairs name the file, the row and the pair", "[io][pool_file][errors]") {
  const scratch_dir scratch;
  const Eigen::MatrixXd phi = awkward_features(2, 5, 6);
  dpb::io::write_trajectory_features(scratch.dir / "set.npy", phi);
  const fs::path set = scratch.dir / "set.npy";
  pool_file_options options;
  options.layout = pool_layout::pairs;
  const auto with_pairs = [&](const std::string& name, const std::string& bytes) {
    options.pairs_file = scratch.write(name, bytes);
    return read_refusal(set, options);
  };
  CHECK_THAT(with_pairs("range.csv", "a,b\n0,1\n2,5\n"),
             Contains("range.csv") && Contains("row 2 (line 3): the pair (2, 5) must index trajectories in [0, 5)") &&
                 Contains(set.string() + " holds N = 5"));
  CHECK_THAT(with_pairs("negative.csv", "a,b\n-1,3\n"), Contains("row 1 (line 2): the pair (-1, 3) must index"));
  CHECK_THAT(with_pairs("self.csv", "a,b\n0,1\n1,0\n3,3\n"),
             Contains("row 3 (line 4): the pair (3, 3) compares a trajectory with itself"));
  CHECK_THAT(with_pairs("fraction.csv", "a,b\n0,1.0\n"),
             Contains("row 1 (line 2), column 2 (\"b\"): \"1.0\" is not an integer"));
  CHECK_THAT(with_pairs("three.csv", "a,b,c\n0,1,2\n"), Contains("line 1 (header) names 3 columns but") &&
                                                            Contains("2 columns (a, b)"));
  CHECK_THAT(with_pairs("ragged.csv", "a,b\n0,1\n2\n"), Contains("row 2 (line 3) has 1 cells"));
  CHECK_THAT(with_pairs("range.npy", npy("<i4", "(2, 2)", [] {
                          std::string data;
                          for (const std::uint32_t v : {0u, 1u, 4u, 7u}) put_le(data, v, 4);
                          return data;
                        }())),
             Contains("range.npy") && Contains("row 2: the pair (4, 7) must index trajectories in [0, 5)"));
  CHECK_THAT(with_pairs("negative.npy", npy("|i1", "(1, 2)", "\x01\xff")), Contains("row 1: the pair (1, -1)"));
  CHECK_THAT(with_pairs("huge.npy", npy("<u8", "(1, 2)", std::string(16, '\xff'))),
             Contains("row 1, column 1 (\"a\") is 18446744073709551615, out of the range of an index"));
  CHECK_THAT(with_pairs("float.npy", npy("<f8", "(1, 2)", std::string(16, '\0'))),
             Contains("float.npy") && Contains("dtype '<f8' is not supported for trajectory indices"));
  CHECK_THAT(with_pairs("wide.npy", npy("<i8", "(1, 3)", std::string(24, '\0'))),
             Contains("shape (1, 3) has 3 columns but a pairs table has 2 columns (a, b)"));
  CHECK_THAT(with_pairs("pairs.txt", "a,b\n0,1\n"), Contains("pairs.txt") && Contains("must be .csv or .npy"));

  // A .csv or .npy pool file has no place for pairs of its own.
  options.pairs_file.clear();
  CHECK_THAT(read_refusal(set, options),
             Contains(set.string()) && Contains("layout \"pairs\" needs options.pairs_file for a .npy pool file"));
  // Pairs in an .npz are checked the same way, naming the array.
  const fs::path npz = scratch.dir / "pairs.npz";
  std::string pairs_data;
  for (const std::int64_t v : {0, 1, 1, 9}) put_le(pairs_data, static_cast<std::uint64_t>(v), 8);
  write_zip(npz, {{"features.npy", npy("<f8", shape_text(5, 2), rows_f8(phi))},
                  {"pairs.npy", npy("<i8", "(2, 2)", pairs_data)}},
            ZIP_CM_DEFLATE);
  CHECK_THAT(read_refusal(npz, options), Contains(npz.string() + ", array \"pairs\": row 2: the pair (1, 9)"));
}

TEST_CASE("pool files: layouts by name, and unknown layouts", "[io][pool_file][errors]") {
  CHECK(dpb::io::pool_layout_from_name("halves") == pool_layout::halves);
  CHECK(dpb::io::pool_layout_from_name("pairs") == pool_layout::pairs);
  CHECK(dpb::io::pool_layout_name(pool_layout::halves) == "halves");
  CHECK(dpb::io::pool_layout_name(pool_layout::pairs) == "pairs");
  CHECK_THROWS_AS(dpb::io::pool_layout_from_name("Halves"), dpb::invalid_argument);
  CHECK_THROWS_WITH(dpb::io::pool_layout_from_name("triples", "pools/driver_features.npz"),
                    Contains("dpb::io::pool_layout_from_name: pools/driver_features.npz: layout \"triples\" is unknown") &&
                        Contains("\"halves\"") && Contains("\"pairs\""));
  CHECK_THROWS_WITH(dpb::io::pool_layout_from_name(""), Contains("layout \"\" is unknown"));

  const scratch_dir scratch;
  const dpb::pair_pool pool = dpb::pair_pool::halves(awkward_features(2, 4, 7));
  pool_file_options bad;
  bad.layout = static_cast<pool_layout>(7);
  CHECK_THROWS_AS(write_pool_file(scratch.dir / "p.npz", pool, bad), dpb::invalid_argument);
  CHECK_THROWS_WITH(write_pool_file(scratch.dir / "p.npz", pool, bad),
                    Contains((scratch.dir / "p.npz").string()) && Contains("layout 7 is no dpb::io::pool_layout"));
  write_pool_file(scratch.dir / "p.npz", pool);
  CHECK_THROWS_AS(read_pool_file(scratch.dir / "p.npz", bad), dpb::invalid_argument);
  CHECK_THROWS_WITH(read_pool_file(scratch.dir / "p.npz", bad), Contains("layout 7 is no dpb::io::pool_layout"));
}

TEST_CASE("pool files: write_pool_file refuses what it could not read back", "[io][pool_file][errors]") {
  const scratch_dir scratch;
  const Eigen::MatrixXd phi = awkward_features(2, 6, 8);
  const dpb::pair_pool listed(phi, {{0, 1}, {2, 3}, {4, 5}});
  const fs::path file = scratch.dir / "p.npz";
  const auto written = [&](const dpb::pair_pool& pool, const pool_file_options& options, const fs::path& to) {
    return refusal<dpb::invalid_argument>([&] { write_pool_file(to, pool, options); });
  };
  CHECK_THAT(written(listed, {}, file), Contains(file.string()) && Contains("not layout \"halves\"") &&
                                            Contains("pair 0 is (0, 1), halves has (0, 3)") &&
                                            Contains("write it with layout pairs"));
  const dpb::pair_pool fewer(phi, {{0, 3}, {1, 4}});
  CHECK_THAT(written(fewer, {}, file), Contains("N = 6 trajectories and K = 2 pairs"));
  pool_file_options pairs;
  pairs.layout = pool_layout::pairs;
  CHECK_THAT(written(listed, pairs, scratch.dir / "p.csv"),
             Contains("layout \"pairs\" needs options.pairs_file for a .csv pool file"));
  pairs.pairs_array = "features";
  CHECK_THAT(written(listed, pairs, file), Contains("the pairs array and the features array are both \"features\""));
  pairs.pairs_file = scratch.dir / "pairs.json";
  CHECK_THAT(written(listed, pairs, file), Contains("pairs.json") && Contains("must be .csv or .npy"));
  CHECK_THAT(written(listed, {}, scratch.dir / "p.json"), Contains("has extension \".json\""));
  pool_file_options names;
  names.names = {"x"};
  CHECK_THAT(written(dpb::pair_pool::halves(phi), names, scratch.dir / "p.csv"),
             Contains("names has 1 entries but the features have d = 2 rows"));
  names.names = {"x", "x"};
  CHECK_THAT(written(dpb::pair_pool::halves(phi), names, scratch.dir / "p.csv"), Contains("repeats"));
  names.names = {"x", "a,b"};
  CHECK_THAT(written(dpb::pair_pool::halves(phi), names, scratch.dir / "p.csv"),
             Contains("names[1] = \"a,b\" cannot be a CSV column name"));
  pool_file_options unnamed;
  unnamed.array = "";
  CHECK_THAT(written(dpb::pair_pool::halves(phi), unnamed, file), Contains("an array name is empty"));
  // Nothing was written by any of these.
  CHECK_FALSE(fs::exists(file));
  CHECK_FALSE(fs::exists(scratch.dir / "p.csv"));
}
