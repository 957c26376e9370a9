#pragma once
// One Python class per environment: its features for random trajectories (the pools' source).

#include "bindings.hpp"

#include <dpb/env/trajectory_store.hpp>

#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dpb::python {

template <class E>
void bind_environment(py::module_& m, const char* name, const char* doc) {
  using namespace pybind11::literals;
  py::class_<E> c(m, name, doc);
  c.def(py::init<>())
      .def_property_readonly("dim", &E::dim, "d, the number of features.")
      .def_property_readonly("parameters", &E::parameters, "Every constant that shapes the features (the cache key).")
      .def_property_readonly_static("name", [](py::handle) { return std::string(E::name); }, "The environment's name.")
      .def(
          "sample_features",
          [](const E& e, std::uint64_t item_seed) {
            Eigen::VectorXd phi;
            {
              py::gil_scoped_release release;
              phi = e.sample_features(item_seed);
            }
            return to_numpy(phi);
          },
          "item_seed"_a, "Φ of the one trajectory whose random inputs come from item_seed, (d,) float64.")
      .def(
          "features",
          [](const E& e, Eigen::Index n, std::uint64_t seed, unsigned threads, std::optional<std::string> cache) {
            Eigen::MatrixXd phi;
            {
              py::gil_scoped_release release;
              phi = cache ? dpb::env::trajectory_features(e, n, seed,
                                                          std::filesystem::path(*cache) / dpb::env::trajectory_cache_name(e, n, seed),
                                                          threads, false)
                          : dpb::env::generate_trajectory_features(e, n, seed, threads, false);
            }
            return rows_to_numpy(phi);
          },
          "n"_a, "seed"_a, py::kw_only(), "threads"_a = 0, "cache"_a = py::none(),
          "Φ of n trajectories of the set `seed`, (n, d) float64; row i from item seed i of the set, the same\n"
          "on any thread count (0: one per hardware thread) and the same set as the C++ library and the\n"
          "reproduction build. With `cache` (a directory), the set is kept there in the library's\n"
          "trajectory cache file and read back when its key matches.");
  if constexpr (requires { E::feature_names; }) {
    c.def_property_readonly_static(
        "feature_names",
        [](py::handle) {
          std::vector<std::string> names;
          for (auto n : E::feature_names) names.emplace_back(n);
          return names;
        },
        "The features' names, Φ_0 … Φ_(d−1).");
  }
  c.def("__repr__", [name](const E&) { return std::string("dpb.env.") + name + "()"; });
}

void bind_tosser(py::module_& m);
void bind_avoiding(py::module_& m);

}  // namespace dpb::python
