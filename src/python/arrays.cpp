// NumPy in and out: the dtype and shape checks, reading in place, copies out.

#include "bindings.hpp"

#include <cstdint>
#include <cstring>
#include <sstream>

namespace dpb::python {

void refuse(const std::string& name, const std::string& what) { throw dpb::invalid_argument(name + " " + what); }

namespace {

std::string shape_text(const py::array& a) {
  std::ostringstream s;
  s << '(';
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

/// `value` as a NumPy array (a list or tuple goes through numpy.asarray), or ValueError.
py::array as_array(const py::handle& value, const char* name) {
  if (py::isinstance<py::array>(value)) return py::reinterpret_borrow<py::array>(value);
  try {
    return py::module_::import("numpy").attr("asarray")(value);
  } catch (py::error_already_set& e) {
    refuse(name, std::string("is not an array of numbers (") + e.what() + ")");
  }
}

/// Whether every value of the 64-bit integer array `a` has |v| ≤ 2⁵³, so float64 holds it exactly.
bool exact_in_double(const py::array& a) {
  if (a.size() == 0) return true;
  constexpr std::int64_t limit = std::int64_t(1) << 53;
  if (a.dtype().kind() == 'u') return a.attr("max")().cast<std::uint64_t>() <= std::uint64_t(limit);
  return a.attr("max")().cast<std::int64_t>() <= limit && a.attr("min")().cast<std::int64_t>() >= -limit;
}

/// `value` as a float64 array holding exactly its values, or ValueError naming `name`.
py::array float64_array(const py::handle& value, const char* name) {
  py::array a = as_array(value, name);
  const char kind = a.dtype().kind();
  const py::ssize_t size = a.dtype().itemsize();
  if (kind == 'f' && size == 8) return a;
  const bool lossless = (kind == 'f' && size < 8) || ((kind == 'i' || kind == 'u') && size <= 4) ||
                        ((kind == 'i' || kind == 'u') && size == 8 && exact_in_double(a)) ||
                        (a.size() == 0 && (kind == 'f' || kind == 'i' || kind == 'u'));
  if (!lossless) {
    if (kind == 'i' || kind == 'u')
      refuse(name, "has dtype " + dtype_text(a) + " with values beyond 2**53, which float64 cannot hold exactly");
    refuse(name, "has dtype " + dtype_text(a) + " but must hold real numbers (float64, or a dtype float64 holds exactly)");
  }
  return a.attr("astype")("float64");
}

/// A float64 array whose strides are positive multiples of 8 bytes (a copy only when they are not).
py::array with_strides(py::array a) {
  for (py::ssize_t i = 0; i < a.ndim(); ++i)
    if (a.strides(i) <= 0 || a.strides(i) % py::ssize_t(sizeof(double)) != 0)
      return py::module_::import("numpy").attr("ascontiguousarray")(a);
  return a;
}

/// `value` as an int64 array of integers (or an empty array of any real dtype), or ValueError.
py::array integer_array(const py::handle& value, const char* name, bool booleans) {
  py::array a = as_array(value, name);
  const char kind = a.dtype().kind();
  if (a.ndim() != 1) refuse(name, "has shape " + shape_text(a) + " but must be 1-D");
  const bool ok = kind == 'i' || (kind == 'u' && (a.dtype().itemsize() < 8 || a.size() == 0 ||
                                                 a.attr("max")().cast<std::uint64_t>() <= std::uint64_t(INT64_MAX))) ||
                  (booleans && kind == 'b') || (a.size() == 0 && kind == 'f');
  if (!ok) refuse(name, "has dtype " + dtype_text(a) + " but must hold integers");
  return a.attr("astype")("int64");
}

}  // namespace

Eigen::MatrixXd rows_matrix(const py::handle& value, const char* name, std::optional<Eigen::Index> d) {
  py::array a = float64_array(value, name);
  if (a.ndim() != 2)
    refuse(name, "has shape " + shape_text(a) + " but must be 2-D, (n, d): one vector of dimension d per row");
  if (d && a.shape(1) != *d)
    refuse(name, "has shape " + shape_text(a) + " but must be (n, " + std::to_string(*d) + ")");
  a = with_strides(std::move(a));
  const Eigen::Index n = a.shape(0), cols = a.shape(1);
  using stride = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;
  const Eigen::Map<const Eigen::MatrixXd, 0, stride> rows(static_cast<const double*>(a.data()), cols, n,
                                                           stride(a.strides(0) / 8, a.strides(1) / 8));
  return rows;
}

Eigen::VectorXd real_vector(const py::handle& value, const char* name, std::optional<Eigen::Index> size) {
  py::array a = float64_array(value, name);
  if (a.ndim() != 1) refuse(name, "has shape " + shape_text(a) + " but must be 1-D");
  if (size && a.shape(0) != *size)
    refuse(name, "has shape " + shape_text(a) + " but must be (" + std::to_string(*size) + ",)");
  a = with_strides(std::move(a));
  const Eigen::Map<const Eigen::VectorXd, 0, Eigen::InnerStride<>> v(static_cast<const double*>(a.data()), a.shape(0),
                                                                     Eigen::InnerStride<>(a.strides(0) / 8));
  return v;
}

std::vector<Eigen::Index> index_vector(const py::handle& value, const char* name) {
  const py::array_t<std::int64_t> a = integer_array(value, name, false);
  const auto r = a.unchecked<1>();
  std::vector<Eigen::Index> out(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) out[static_cast<std::size_t>(i)] = r(i);
  return out;
}

std::vector<int> label_vector(const py::handle& value, const char* name) {
  const py::array_t<std::int64_t> a = integer_array(value, name, true);
  const auto r = a.unchecked<1>();
  std::vector<int> out(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    if (r(i) != 0 && r(i) != 1)
      throw dpb::invalid_argument(std::string(name) + "[" + std::to_string(i) + "] = " + std::to_string(r(i)) +
                                  " must be 0 (B preferred) or 1 (A preferred)");
    out[static_cast<std::size_t>(i)] = int(r(i));
  }
  return out;
}

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  if (v.size() > 0) std::memcpy(out.mutable_data(), v.data(), sizeof(double) * std::size_t(v.size()));
  return out;
}

py::array_t<double> rows_to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> out({m.cols(), m.rows()});
  if (m.size() > 0) std::memcpy(out.mutable_data(), m.data(), sizeof(double) * std::size_t(m.size()));
  return out;
}

py::array_t<double> rows_view(const Eigen::MatrixXd& m, py::handle owner) {
  const py::ssize_t row = py::ssize_t(sizeof(double)) * m.rows();
  py::array_t<double> out({py::ssize_t(m.cols()), py::ssize_t(m.rows())}, {row, py::ssize_t(sizeof(double))}, m.data(),
                          owner);
  out.attr("setflags")(py::arg("write") = false);
  return out;
}

}  // namespace dpb::python
