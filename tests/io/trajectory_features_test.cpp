// Tests of include/dpb/io/trajectory_features.hpp: a user's trajectory set from CSV and .npy.
// Every fixture is written here byte by byte (the .npy ones from the format's specification), and
// every expected value is a literal of this file.

#include <dpb/io/trajectory_features.hpp>

#include "scratch_dir.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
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
using dpb::io::read_trajectory_feature_names;
using dpb::io::read_trajectory_features;

/// This test's scratch directories.
struct scratch_dir : dpb_test::scratch_dir {
  scratch_dir() : dpb_test::scratch_dir("dpb_trajectory_features_") {}
};

/// The message of the trajectory_features_error that reading `file` throws (a test failure if it
/// throws nothing or another exception).
std::string refusal(const fs::path& file) {
  try {
    (void)read_trajectory_features(file);
  } catch (const dpb::io::trajectory_features_error& e) {
    CHECK_THROWS_AS(read_trajectory_features(file), dpb::invalid_argument);  // the documented base
    return e.what();
  }
  FAIL("read_trajectory_features accepted " << file);
  return {};
}

void put_le(std::string& out, std::uint64_t v, int width) {
  for (int b = 0; b < width; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xff));
}

std::string f8(std::initializer_list<double> values) {
  std::string out;
  for (const double x : values) put_le(out, std::bit_cast<std::uint64_t>(x), 8);
  return out;
}

std::string f4(std::initializer_list<float> values) {
  std::string out;
  for (const float x : values) put_le(out, std::bit_cast<std::uint32_t>(x), 4);
  return out;
}

/// A .npy file as the NumPy format specification lays it out: the magic "\x93NUMPY", the version
/// (major.0), the header length (2 bytes little-endian in version 1, 4 in versions 2 and 3), the
/// header dict padded with spaces and ended by '\n' so the preamble and header fill a multiple of
/// 64 bytes, then the data.
std::string npy(const std::string& dict, const std::string& data, int major = 1) {
  const std::size_t preamble = major == 1 ? 10 : 12;
  std::string header = dict;
  while ((preamble + header.size() + 1) % 64 != 0) header.push_back(' ');
  header.push_back('\n');
  std::string out = "\x93NUMPY";
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  put_le(out, header.size(), major == 1 ? 2 : 4);
  return out + header + data;
}

std::string dict(const std::string& descr, bool fortran, const std::string& shape) {
  return "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': " + shape +
         ", }";
}

/// The array [[1, 2, 3], [4, 5, 6]] (N = 2 trajectories, d = 3 features) read as Φ = its transpose.
void check_one_to_six(const Eigen::MatrixXd& phi) {
  REQUIRE(phi.rows() == 3);
  REQUIRE(phi.cols() == 2);
  for (int c = 0; c < 3; ++c) {
    CHECK(phi(c, 0) == 1.0 + c);
    CHECK(phi(c, 1) == 4.0 + c);
  }
}

}  // namespace

TEST_CASE("trajectory features: CSV values are read exactly, one column per row of the file", "[io][features]") {
  const scratch_dir scratch;
  const fs::path file = scratch.write("set.csv",
                                      "x,speed,z\n"
                                      "0.1,-3e-7,12345.678\n"
                                      "  1 ,\t2.5, -0\n"
                                      "4.9406564584124654e-324,1.7976931348623157e308,.5\n");
  const Eigen::MatrixXd phi = read_trajectory_features(file);
  REQUIRE(phi.rows() == 3);
  REQUIRE(phi.cols() == 3);
  CHECK(phi(0, 0) == 0.1);
  CHECK(phi(1, 0) == -3e-7);
  CHECK(phi(2, 0) == 12345.678);
  CHECK(phi(0, 1) == 1.0);
  CHECK(phi(1, 1) == 2.5);
  CHECK(phi(2, 1) == 0.0);
  CHECK(std::signbit(phi(2, 1)));
  CHECK(phi(0, 2) == std::numeric_limits<double>::denorm_min());
  CHECK(phi(1, 2) == std::numeric_limits<double>::max());
  CHECK(phi(2, 2) == 0.5);
  CHECK(read_trajectory_feature_names(file) == std::vector<std::string>{"x", "speed", "z"});
  dpb::io::check_trajectory_features(phi, 3, file);
}

TEST_CASE("trajectory features: CSV with CRLF, a byte-order mark, padded names and blank lines at the end",
          "[io][features]") {
  const scratch_dir scratch;
  const fs::path file = scratch.write("Robot.CSV", "\xEF\xBB\xBF" "a , b\r\n1,2\r\n3,4\r\n\r\n  \r\n\n");
  const Eigen::MatrixXd phi = read_trajectory_features(file);
  REQUIRE(phi.rows() == 2);
  REQUIRE(phi.cols() == 2);
  CHECK(phi(0, 0) == 1.0);
  CHECK(phi(1, 0) == 2.0);
  CHECK(phi(0, 1) == 3.0);
  CHECK(phi(1, 1) == 4.0);
  CHECK(read_trajectory_feature_names(file) == std::vector<std::string>{"a", "b"});

  // The last line may also end without a newline.
  const fs::path unterminated = scratch.write("last.csv", "a\r\n7");
  const Eigen::MatrixXd one = read_trajectory_features(unterminated);
  REQUIRE(one.rows() == 1);
  REQUIRE(one.cols() == 1);
  CHECK(one(0, 0) == 7.0);
}

TEST_CASE("trajectory features: npy <f8 in C and in Fortran order", "[io][features]") {
  const scratch_dir scratch;
  const fs::path c_order = scratch.write("c.npy", npy(dict("<f8", false, "(2, 3)"), f8({1, 2, 3, 4, 5, 6})));
  check_one_to_six(read_trajectory_features(c_order));
  // Fortran order stores the same array column after column.
  const fs::path f_order = scratch.write("f.NPY", npy(dict("<f8", true, "(2, 3)"), f8({1, 4, 2, 5, 3, 6})));
  check_one_to_six(read_trajectory_features(f_order));
  CHECK(read_trajectory_feature_names(f_order) == std::vector<std::string>{"f1", "f2", "f3"});

  const fs::path exact = scratch.write("exact.npy", npy(dict("<f8", false, "(1, 3)"), f8({0.1, -3e-7, 12345.678})));
  const Eigen::MatrixXd phi = read_trajectory_features(exact);
  REQUIRE(phi.rows() == 3);
  REQUIRE(phi.cols() == 1);
  CHECK(phi(0, 0) == 0.1);
  CHECK(phi(1, 0) == -3e-7);
  CHECK(phi(2, 0) == 12345.678);
}

TEST_CASE("trajectory features: npy <f4 is widened exactly", "[io][features]") {
  const scratch_dir scratch;
  const fs::path file = scratch.write("f4.npy", npy(dict("<f4", false, "(2, 2)"), f4({0.1f, -1.25f, 3.0f, 1e-30f})));
  const Eigen::MatrixXd phi = read_trajectory_features(file);
  REQUIRE(phi.rows() == 2);
  REQUIRE(phi.cols() == 2);
  CHECK(phi(0, 0) == static_cast<double>(0.1f));
  CHECK(phi(1, 0) == -1.25);
  CHECK(phi(0, 1) == 3.0);
  CHECK(phi(1, 1) == static_cast<double>(1e-30f));

  const fs::path fortran = scratch.write("f4f.npy", npy(dict("<f4", true, "(2, 3)"), f4({1, 4, 2, 5, 3, 6})));
  check_one_to_six(read_trajectory_features(fortran));
}

TEST_CASE("trajectory features: npy format versions 2.0 and 3.0, and other spellings of the header",
          "[io][features]") {
  const scratch_dir scratch;
  check_one_to_six(
      read_trajectory_features(scratch.write("v2.npy", npy(dict("<f8", false, "(2, 3)"), f8({1, 2, 3, 4, 5, 6}), 2))));
  check_one_to_six(
      read_trajectory_features(scratch.write("v3.npy", npy(dict("<f8", true, "(2, 3)"), f8({1, 4, 2, 5, 3, 6}), 3))));
  // Keys in another order, double quotes, no trailing comma, a trailing comma in the shape.
  const std::string other = R"({"shape": (2,3,), "fortran_order": False, "descr": "<f8"})";
  check_one_to_six(read_trajectory_features(scratch.write("other.npy", npy(other, f8({1, 2, 3, 4, 5, 6})))));
}

TEST_CASE("trajectory features: a file numpy.save wrote", "[io][features][numpy]") {
  const scratch_dir scratch;
  if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0) {
    WARN("skipped: /usr/bin/python3 with numpy is not available");
    return;
  }
  const std::string dir = scratch.dir.string();
  const std::string script =
      "import numpy as np\n"
      "a = np.array([[0.1, -3e-7, 12345.678], [4.0, 5.0, 6.0]])\n"
      "np.save('" + dir + "/c.npy', a)\n"
      "np.save('" + dir + "/f.npy', np.asfortranarray(a))\n"
      "np.save('" + dir + "/s.npy', a.astype(np.float32))\n";
  const fs::path py = scratch.write("save.py", script);
  REQUIRE(std::system(("/usr/bin/python3 " + py.string()).c_str()) == 0);
  for (const char* name : {"c.npy", "f.npy"}) {
    INFO(name);
    const Eigen::MatrixXd phi = read_trajectory_features(scratch.dir / name);
    REQUIRE(phi.rows() == 3);
    REQUIRE(phi.cols() == 2);
    CHECK(phi(0, 0) == 0.1);
    CHECK(phi(1, 0) == -3e-7);
    CHECK(phi(2, 0) == 12345.678);
    CHECK(phi(0, 1) == 4.0);
    CHECK(phi(1, 1) == 5.0);
    CHECK(phi(2, 1) == 6.0);
  }
  const Eigen::MatrixXd single = read_trajectory_features(scratch.dir / "s.npy");
  REQUIRE(single.rows() == 3);
  REQUIRE(single.cols() == 2);
  // astype(np.float32) rounds the doubles to float, as static_cast does.
  CHECK(single(0, 0) == static_cast<double>(static_cast<float>(0.1)));
  CHECK(single(1, 0) == static_cast<double>(static_cast<float>(-3e-7)));
  CHECK(single(2, 0) == static_cast<double>(static_cast<float>(12345.678)));
  CHECK(single(2, 1) == 6.0);
}

TEST_CASE("trajectory features: ragged CSV rows name the row, the line and the column", "[io][features][errors]") {
  const scratch_dir scratch;
  const fs::path few = scratch.write("few.csv", "x,speed,z\n1,2,3\n4,5,6\n7,8\n");
  CHECK_THAT(refusal(few), Contains(few.string()) && Contains("row 3 (line 4) has 2 cells") &&
                               Contains("names 3 columns") && Contains("column 3 (\"z\") is missing"));
  const fs::path many = scratch.write("many.csv", "x,speed,z\n1,2,3,4\n");
  CHECK_THAT(refusal(many), Contains(many.string()) && Contains("row 1 (line 2) has 4 cells") &&
                                Contains("column 4 has no name"));
  const fs::path trailing_comma = scratch.write("comma.csv", "x,speed,z\n1,2,3\n1,2,3,\n");
  CHECK_THAT(refusal(trailing_comma), Contains("row 2 (line 3) has 4 cells"));
  const fs::path blank = scratch.write("blank.csv", "x,speed,z\n1,2,3\n\n4,5,6\n");
  CHECK_THAT(refusal(blank), Contains(blank.string()) && Contains("row 2 (line 3) is blank"));
}

TEST_CASE("trajectory features: an empty or non-numeric CSV cell names its row and column", "[io][features][errors]") {
  const scratch_dir scratch;
  const fs::path empty = scratch.write("empty.csv", "x,speed,z\n1,2,3\n1,2,3\n4, ,6\n");
  REQUIRE_THROWS_WITH(read_trajectory_features(empty),
                      Contains(empty.string()) && Contains("row 3 (line 4), column 2 (\"speed\") is empty"));
  for (const char* cell : {"abc", "1.5x", "+1", "0x10", "\"2\"", "1 2", "--1", "1e"}) {
    INFO(cell);
    const fs::path file = scratch.write("text.csv", std::string("x,speed,z\n1,2,3\n4,5,") + cell + "\n");
    CHECK_THAT(refusal(file), Contains(file.string()) && Contains("row 2 (line 3), column 3 (\"z\")") &&
                                  Contains("is not a number"));
  }
  for (const char* cell : {"1e400", "-1e400", "1e-400"}) {
    INFO(cell);
    const fs::path file = scratch.write("range.csv", std::string("x,speed,z\n") + cell + ",1,1\n");
    CHECK_THAT(refusal(file), Contains(file.string()) && Contains("row 1 (line 2), column 1 (\"x\")") &&
                                  Contains("out of the range"));
  }
}

TEST_CASE("trajectory features: NaN and infinities are refused with their place", "[io][features][errors]") {
  const scratch_dir scratch;
  for (const char* cell : {"nan", "NaN", "inf", "-inf", "Infinity"}) {
    INFO(cell);
    const fs::path file = scratch.write("nan.csv", std::string("x,speed,z\n1,2,3\n4,") + cell + ",6\n");
    CHECK_THAT(refusal(file), Contains(file.string()) && Contains("row 2 (line 3), column 2 (\"speed\")") &&
                                  Contains("not finite"));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Element (row 2, column 3) of a 2×3 array, in C and in Fortran order.
  const fs::path c_nan = scratch.write("c.npy", npy(dict("<f8", false, "(2, 3)"), f8({1, 2, 3, 4, 5, nan})));
  CHECK_THAT(refusal(c_nan), Contains(c_nan.string()) && Contains("row 2, column 3 (\"f3\") is nan"));
  const fs::path f_inf = scratch.write("f.npy", npy(dict("<f8", true, "(2, 3)"), f8({1, 4, 2, 5, 3, -inf})));
  CHECK_THAT(refusal(f_inf), Contains(f_inf.string()) && Contains("row 2, column 3 (\"f3\") is -inf"));
  const fs::path f4_inf = scratch.write("s.npy", npy(dict("<f4", false, "(2, 2)"),
                                                     f4({1, std::numeric_limits<float>::infinity(), 3, 4})));
  CHECK_THAT(refusal(f4_inf), Contains(f4_inf.string()) && Contains("row 1, column 2 (\"f2\") is inf"));
}

TEST_CASE("trajectory features: a CSV header must name every column once", "[io][features][errors]") {
  const scratch_dir scratch;
  const fs::path duplicate = scratch.write("dup.csv", "x,speed, x\n1,2,3\n");
  CHECK_THAT(refusal(duplicate), Contains(duplicate.string()) && Contains("line 1 (header): column 3") &&
                                     Contains("repeats the name \"x\""));
  const fs::path empty_name = scratch.write("noname.csv", "x,,z\n1,2,3\n");
  CHECK_THAT(refusal(empty_name),
             Contains(empty_name.string()) && Contains("the name of column 2 is empty"));
  const fs::path blank_name = scratch.write("blankname.csv", "x,speed,  \n1,2,3\n");
  CHECK_THAT(refusal(blank_name), Contains("the name of column 3 is empty"));
  const fs::path quoted = scratch.write("quoted.csv", "\"x\",y\n1,2\n");
  CHECK_THAT(refusal(quoted), Contains(quoted.string()) && Contains("column 1") && Contains("quoted"));
  const fs::path blank_header = scratch.write("blankheader.csv", "\n1,2\n");
  CHECK_THAT(refusal(blank_header), Contains("the name of column 1 is empty"));
}

TEST_CASE("trajectory features: a file without data rows is refused", "[io][features][errors]") {
  const scratch_dir scratch;
  for (const char* text : {"x,y\n", "x,y", "x,y\r\n\r\n\n"}) {
    const fs::path file = scratch.write("header.csv", text);
    CHECK_THAT(refusal(file), Contains(file.string()) && Contains("no data rows"));
  }
  for (const char* text : {"", "\n\n", "\xEF\xBB\xBF"}) {
    const fs::path file = scratch.write("empty.csv", text);
    CHECK_THAT(refusal(file), Contains(file.string()) && Contains("is empty"));
  }
  const fs::path no_rows = scratch.write("rows.npy", npy(dict("<f8", false, "(0, 3)"), ""));
  CHECK_THAT(refusal(no_rows), Contains(no_rows.string()) && Contains("no data rows"));
  const fs::path no_columns = scratch.write("cols.npy", npy(dict("<f8", false, "(3, 0)"), ""));
  CHECK_THAT(refusal(no_columns), Contains(no_columns.string()) && Contains("no feature columns"));
}

TEST_CASE("trajectory features: npy of another dtype or ndim is refused", "[io][features][errors]") {
  const scratch_dir scratch;
  for (const char* descr : {">f8", "<i8", "|f8", "<f2", "<c16", "f8"}) {
    INFO(descr);
    const fs::path file = scratch.write("dtype.npy", npy(dict(descr, false, "(2, 3)"), f8({1, 2, 3, 4, 5, 6})));
    CHECK_THAT(refusal(file), Contains(file.string()) && Contains(std::string("dtype '") + descr + "'"));
  }
  const fs::path structured = scratch.write(
      "struct.npy", npy("{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (2,), }", f8({1, 2})));
  CHECK_THAT(refusal(structured), Contains(structured.string()) && Contains("'descr' is not a string"));
  const fs::path one = scratch.write("1d.npy", npy(dict("<f8", false, "(6,)"), f8({1, 2, 3, 4, 5, 6})));
  CHECK_THAT(refusal(one), Contains(one.string()) && Contains("shape (6,) has ndim 1"));
  const fs::path three = scratch.write("3d.npy", npy(dict("<f8", false, "(1, 2, 3)"), f8({1, 2, 3, 4, 5, 6})));
  CHECK_THAT(refusal(three), Contains(three.string()) && Contains("shape (1, 2, 3) has ndim 3"));
  const fs::path scalar = scratch.write("0d.npy", npy(dict("<f8", false, "()"), f8({1})));
  CHECK_THAT(refusal(scalar), Contains("has ndim 0"));
}

TEST_CASE("trajectory features: truncated or damaged npy files are refused", "[io][features][errors]") {
  const scratch_dir scratch;
  const std::string good = npy(dict("<f8", false, "(2, 3)"), f8({1, 2, 3, 4, 5, 6}));

  const fs::path short_data = scratch.write("short.npy", good.substr(0, good.size() - 1));
  CHECK_THAT(refusal(short_data),
             Contains(short_data.string()) && Contains("holds 47 bytes of data") && Contains("needs 48 (truncated)"));
  const fs::path long_data = scratch.write("long.npy", good + "x");
  CHECK_THAT(refusal(long_data), Contains(long_data.string()) && Contains("needs 48 (trailing bytes)"));
  const fs::path short_header = scratch.write("header.npy", good.substr(0, 40));
  CHECK_THAT(refusal(short_header), Contains(short_header.string()) && Contains("truncated"));
  const fs::path short_length = scratch.write("length.npy", good.substr(0, 9));
  CHECK_THAT(refusal(short_length), Contains(short_length.string()) && Contains("truncated"));
  const fs::path huge = scratch.write("huge.npy", npy(dict("<f8", false, "(4294967296, 4294967296)"), f8({1})));
  CHECK_THAT(refusal(huge), Contains(huge.string()) && Contains("too large"));

  std::string magic = good;
  magic[1] = 'n';
  const fs::path bad_magic = scratch.write("magic.npy", magic);
  CHECK_THAT(refusal(bad_magic), Contains(bad_magic.string()) && Contains("magic"));
  const fs::path csv_as_npy = scratch.write("text.npy", "x,y\n1,2\n");
  CHECK_THAT(refusal(csv_as_npy), Contains(csv_as_npy.string()) && Contains("not a .npy file"));
  const fs::path tiny = scratch.write("tiny.npy", "\x93NUM");
  CHECK_THAT(refusal(tiny), Contains("not a .npy file"));

  std::string version = good;
  version[6] = 4;
  const fs::path v4 = scratch.write("v4.npy", version);
  CHECK_THAT(refusal(v4), Contains(v4.string()) && Contains("version 4.0 is not supported"));
  version[6] = 1;
  version[7] = 1;
  const fs::path v11 = scratch.write("v11.npy", version);
  CHECK_THAT(refusal(v11), Contains("version 1.1 is not supported"));
}

TEST_CASE("trajectory features: a malformed npy header dict is refused", "[io][features][errors]") {
  const scratch_dir scratch;
  const std::string data = f8({1, 2, 3, 4, 5, 6});
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{'descr': '<f8', 'shape': (2, 3), }", "'fortran_order' is missing"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), 'extra': 1, }", "unexpected key 'extra'"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), 'shape': (2, 3)}", "appears twice"},
      {"{'descr': '<f8', 'fortran_order': 0, 'shape': (2, 3), }", "must be True or False"},
      {"{'descr': '<f8', 'fortran_order': Falsey, 'shape': (2, 3), }", "must be True or False"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, -3), }", "non-negative integers"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2L, 3L), }", "expected ','"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': [2, 3], }", "expected '('"},
      {"{'descr': '<f8' 'fortran_order': False, 'shape': (2, 3), }", "expected ','"},
      {"{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), } x", "after the closing '}'"},
      {"{'descr': '<f8, 'fortran_order': False, 'shape': (2, 3), }", "malformed"},
      {"'descr': '<f8', 'fortran_order': False, 'shape': (2, 3)", "expected '{'"},
  };
  for (const auto& [header, expected] : cases) {
    INFO(header);
    const fs::path file = scratch.write("dict.npy", npy(header, data));
    CHECK_THAT(refusal(file),
               Contains(file.string()) && Contains("header dict is malformed") && Contains(expected));
  }
}

TEST_CASE("trajectory features: missing, unreadable and unknown files are refused", "[io][features][errors]") {
  const scratch_dir scratch;
  const fs::path missing = scratch.dir / "missing.csv";
  CHECK_THAT(refusal(missing), Contains(missing.string()) && Contains("cannot be read"));
  CHECK_THROWS_WITH(read_trajectory_feature_names(missing),
                    Contains("read_trajectory_feature_names") && Contains(missing.string()));
  const fs::path missing_npy = scratch.dir / "missing.npy";
  CHECK_THAT(refusal(missing_npy), Contains(missing_npy.string()) && Contains("cannot be read"));
  const fs::path directory = scratch.dir / "folder.csv";
  fs::create_directory(directory);
  CHECK_THAT(refusal(directory), Contains(directory.string()) && Contains("cannot be read"));
  for (const char* name : {"set.txt", "set", "set.csv.gz", "set.npz"}) {
    const fs::path file = scratch.write(name, "x\n1\n");
    CHECK_THAT(refusal(file), Contains(file.string()) && Contains("must be .csv or .npy"));
  }
  CHECK_THAT(refusal(scratch.dir / "set.npz"), Contains("dpb::io::read_pool_file"));
  CHECK_THAT(refusal(scratch.dir / "set"), Contains("has no extension"));
  CHECK_THAT(refusal(scratch.dir / "set.txt"), Contains("has extension \".txt\""));
}

TEST_CASE("trajectory features: check_trajectory_features names the file and both dimensions", "[io][features]") {
  const fs::path file = "robot/features.csv";
  const Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(3, 5);
  CHECK_NOTHROW(dpb::io::check_trajectory_features(phi, 3, file));
  REQUIRE_THROWS_AS(dpb::io::check_trajectory_features(phi, 4, file), dpb::invalid_argument);
  REQUIRE_THROWS_WITH(dpb::io::check_trajectory_features(phi, 4, file),
                      Contains("robot/features.csv") && Contains("d = 3") && Contains("d = 4"));
}

TEST_CASE("trajectory features: write_trajectory_features reads back bit for bit", "[io][features][write]") {
  const scratch_dir scratch;
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> decade(-300, 300);
  Eigen::MatrixXd phi(3, 50);
  for (auto& x : phi.reshaped()) x = normal(rng) * std::pow(10.0, decade(rng));
  const std::vector<double> specials = {-0.0, 0.0, std::numeric_limits<double>::denorm_min(),
                                        -std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
                                        std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                                        0.1, 1.0 / 3.0, 12345.678, 1e23, 5e-324};
  for (std::size_t k = 0; k < specials.size(); ++k) phi.reshaped()(static_cast<Eigen::Index>(k)) = specials[k];
  const auto same_bits = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    if (x.rows() != y.rows() || x.cols() != y.cols()) return false;
    for (Eigen::Index k = 0; k < x.size(); ++k)
      if (std::bit_cast<std::uint64_t>(x.reshaped()(k)) != std::bit_cast<std::uint64_t>(y.reshaped()(k))) return false;
    return true;
  };
  for (const char* name : {"set.csv", "set.npy", "SET.CSV", "deeper/dir/set.npy"}) {
    INFO(name);
    dpb::io::write_trajectory_features(scratch.dir / name, phi);
    CHECK(same_bits(read_trajectory_features(scratch.dir / name), phi));
    CHECK(read_trajectory_feature_names(scratch.dir / name) == std::vector<std::string>{"f1", "f2", "f3"});
  }
  dpb::io::write_trajectory_features(scratch.dir / "named.csv", phi, {"speed", "lane", "heading"});
  CHECK(same_bits(read_trajectory_features(scratch.dir / "named.csv"), phi));
  CHECK(read_trajectory_feature_names(scratch.dir / "named.csv") ==
        std::vector<std::string>{"speed", "lane", "heading"});

  // The CSV is a header and one line per trajectory; the .npy is numpy.save's layout, byte for byte.
  const Eigen::MatrixXd small = (Eigen::MatrixXd(2, 2) << 0.1, -0.0, 2.5, 1e-300).finished();
  dpb::io::write_trajectory_features(scratch.dir / "small.csv", small, {"x", "y"});
  std::ifstream csv(scratch.dir / "small.csv", std::ios::binary);
  CHECK(std::string(std::istreambuf_iterator<char>(csv), {}) == "x,y\n0.1,2.5\n-0,1e-300\n");
  dpb::io::write_trajectory_features(scratch.dir / "small.npy", small);
  std::ifstream npy_file(scratch.dir / "small.npy", std::ios::binary);
  CHECK(std::string(std::istreambuf_iterator<char>(npy_file), {}) ==
        npy(dict("<f8", false, "(2, 2)"), f8({0.1, 2.5, -0.0, 1e-300})));
}

TEST_CASE("trajectory features: write_trajectory_features refuses what no reader would take back",
          "[io][features][write][errors]") {
  const scratch_dir scratch;
  const Eigen::MatrixXd phi = Eigen::MatrixXd::Ones(2, 3);
  const auto refused = [&](const fs::path& file, const Eigen::MatrixXd& m, const std::vector<std::string>& names) {
    try {
      dpb::io::write_trajectory_features(file, m, names);
    } catch (const dpb::invalid_argument& e) {
      CHECK_FALSE(fs::exists(file));
      return std::string(e.what());
    }
    FAIL("write_trajectory_features accepted " << file);
    return std::string();
  };
  CHECK_THAT(refused(scratch.dir / "set.txt", phi, {}),
             Contains("dpb::io::write_trajectory_features") && Contains("has extension \".txt\""));
  Eigen::MatrixXd nan = phi;
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THAT(refused(scratch.dir / "nan.npy", nan, {}), Contains("features(1, 2) = nan must be finite"));
  CHECK_THAT(refused(scratch.dir / "empty.csv", Eigen::MatrixXd(2, 0), {}), Contains("features is 2x0"));
  CHECK_THAT(refused(scratch.dir / "n.csv", phi, {"x"}), Contains("names has 1 entries but the features have d = 2"));
  for (const char* bad : {"", " x", "a,b", "say \"hi\"", "two\nlines"}) {
    INFO(bad);
    CHECK_THAT(refused(scratch.dir / "n.csv", phi, {"ok", bad}), Contains("cannot be a CSV column name"));
  }
  CHECK_THAT(refused(scratch.dir / "n.csv", phi, {"x", "x"}), Contains("names[1] = \"x\" repeats an earlier name"));
}
