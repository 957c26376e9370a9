// The module dpb._dpb: the library's errors as Python exceptions, the pools, and the other
// translation units' classes.

#include "bindings.hpp"

#include <pybind11/stl.h>

namespace dpb::python {

using namespace pybind11::literals;

void bind_errors(py::module_& m) {
  static py::exception<dpb::invalid_argument> invalid(m, "InvalidArgument", PyExc_ValueError);
  static py::exception<dpb::format_error> format(m, "FormatError", PyExc_ValueError);
  static py::exception<dpb::numerical_error> numerical(m, "NumericalError", PyExc_ArithmeticError);
  invalid.doc() = "An argument out of range, named with its value (the library's dpb::invalid_argument).";
  format.doc() = "Damaged or foreign saved state or file (the library's dpb::format_error).";
  numerical.doc() = "A computation that could not give a finite result (the library's dpb::numerical_error).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dpb::invalid_argument& e) {
      invalid(e.what());
    } catch (const dpb::format_error& e) {
      format(e.what());
    } catch (const dpb::numerical_error& e) {
      numerical(e.what());
    }
  });
}

any_pool pool_from(const py::handle& pool, const char* name) {
  if (py::isinstance<dpb::pair_pool>(pool)) return pool.cast<pair_pool_ptr>();
  if (py::isinstance<dpb::fixed_pool>(pool)) return pool.cast<fixed_pool_ptr>();
  refuse(name, "must be a dpb.PairPool or a dpb.FixedPool, not " +
                   py::str(py::type::handle_of(pool).attr("__name__")).cast<std::string>());
}

namespace {

std::vector<dpb::trajectory_pair> pairs_from(const py::handle& value, const char* name) {
  py::array a = py::module_::import("numpy").attr("asarray")(value);
  if (a.ndim() != 2 || a.shape(1) != 2) {
    const std::string shape = py::str(py::tuple(a.attr("shape"))).cast<std::string>();
    refuse(name, "has shape " + shape + " but must be (K, 2): one pair (a, b) of trajectory indices per row");
  }
  const std::vector<Eigen::Index> flat = index_vector(a.attr("reshape")(-1), name);
  std::vector<dpb::trajectory_pair> pairs(flat.size() / 2);
  for (std::size_t j = 0; j < pairs.size(); ++j) pairs[j] = {flat[2 * j], flat[2 * j + 1]};
  return pairs;
}

py::array_t<std::int64_t> pairs_array(const dpb::pair_pool& pool) {
  py::array_t<std::int64_t> out({py::ssize_t(pool.size()), py::ssize_t(2)});
  auto w = out.mutable_unchecked<2>();
  for (Eigen::Index j = 0; j < pool.size(); ++j) {
    const dpb::trajectory_pair p = *pool.pair(j);
    w(j, 0) = p.a;
    w(j, 1) = p.b;
  }
  return out;
}

constexpr const char* pair_pool_doc = R"doc(A pool of queries over a trajectory set: candidate j asks about trajectories (a_j, b_j), X_j = Φ_a − Φ_b.

Args:
    phi: (N, d) array, the features of N trajectories, one per row (float64 is read in place in
        either memory order; another dtype that float64 holds exactly is converted first). The pool
        keeps its own copy, so later changes to ``phi`` do not reach it.
    pairs: (K, 2) integer array, the trajectory indices (a, b) of each candidate.

Use ``PairPool.halves(phi)`` for the paper's pools (trajectory i against i + N/2).
)doc";

constexpr const char* fixed_pool_doc = R"doc(A pool of K given query vectors X, with no trajectories behind them.

Args:
    X: (K, d) array, one query vector per row (read as for PairPool's phi; the pool keeps a copy).
)doc";

}  // namespace

void bind_pools(py::module_& m) {
  py::class_<dpb::pair_pool, pair_pool_ptr>(m, "PairPool", pair_pool_doc)
      .def(py::init([](py::handle phi, py::handle pairs) {
             return std::make_shared<dpb::pair_pool>(rows_matrix(phi, "dpb.PairPool: phi"),
                                                     pairs_from(pairs, "dpb.PairPool: pairs"));
           }),
           "phi"_a, "pairs"_a)
      .def_static(
          "halves", [](py::handle phi) { return std::make_shared<dpb::pair_pool>(dpb::pair_pool::halves(rows_matrix(phi, "dpb.PairPool.halves: phi"))); },
          "phi"_a,
          R"doc(The paper's pool on ``phi`` ((N, d), N even): candidate i is trajectory i against i + N/2, so K = N/2.)doc")
      .def_property_readonly(
          "features", [](py::object self) { return rows_view(self.cast<const dpb::pair_pool&>().features(), self); },
          "Φ, (N, d) float64, read-only view of the pool's own copy.")
      .def_property_readonly(
          "candidates", [](py::object self) { return rows_view(self.cast<const dpb::pair_pool&>().candidates(), self); },
          "The query vectors X, (K, d) float64, read-only view.")
      .def_property_readonly("pairs", &pairs_array, "(K, 2) int64: the trajectories (a, b) of each candidate (a copy).")
      .def_property_readonly("dim", &dpb::pair_pool::dim, "d.")
      .def_property_readonly("size", &dpb::pair_pool::size, "K, the number of candidates.")
      .def("__len__", &dpb::pair_pool::size)
      .def(py::pickle(
          [](const dpb::pair_pool& p) { return py::make_tuple(rows_to_numpy(p.features()), pairs_array(p)); },
          [](const py::tuple& t) {
            if (t.size() != 2) throw dpb::format_error("dpb.PairPool: a pickled state of " + std::to_string(t.size()) + " parts, not 2");
            return std::make_shared<dpb::pair_pool>(rows_matrix(t[0], "dpb.PairPool: phi"), pairs_from(t[1], "dpb.PairPool: pairs"));
          }))
      .def("__repr__", [](const dpb::pair_pool& p) {
        return "dpb.PairPool(N=" + std::to_string(p.features().cols()) + ", d=" + std::to_string(p.dim()) +
               ", K=" + std::to_string(p.size()) + ")";
      });

  py::class_<dpb::fixed_pool, fixed_pool_ptr>(m, "FixedPool", fixed_pool_doc)
      .def(py::init([](py::handle x) { return std::make_shared<dpb::fixed_pool>(rows_matrix(x, "dpb.FixedPool: X")); }), "X"_a)
      .def_property_readonly(
          "candidates", [](py::object self) { return rows_view(self.cast<const dpb::fixed_pool&>().candidates(), self); },
          "The query vectors X, (K, d) float64, read-only view of the pool's own copy.")
      .def_property_readonly("dim", &dpb::fixed_pool::dim, "d.")
      .def_property_readonly("size", &dpb::fixed_pool::size, "K, the number of candidates.")
      .def("__len__", &dpb::fixed_pool::size)
      .def(py::pickle([](const dpb::fixed_pool& p) { return py::make_tuple(rows_to_numpy(p.candidates())); },
                      [](const py::tuple& t) {
                        if (t.size() != 1) throw dpb::format_error("dpb.FixedPool: a pickled state of " + std::to_string(t.size()) + " parts, not 1");
                        return std::make_shared<dpb::fixed_pool>(rows_matrix(t[0], "dpb.FixedPool: X"));
                      }))
      .def("__repr__", [](const dpb::fixed_pool& p) {
        return "dpb.FixedPool(d=" + std::to_string(p.dim()) + ", K=" + std::to_string(p.size()) + ")";
      });
}

}  // namespace dpb::python

PYBIND11_MODULE(_dpb, m) {
  using namespace dpb::python;
  m.doc() = "The compiled part of dpb; import dpb, not dpb._dpb.";
  m.attr("__version__") = DPB_PYTHON_VERSION;
  bind_errors(m);
  bind_pools(m);
  bind_learners(m);
  bind_baselines(m);
  bind_sim(m);
  py::module_ env = m.def_submodule("env", "The paper's simulated environments: features of random trajectories.");
  bind_env(env);
}
