// The paper's six baselines (dpb/baselines/paper_baselines.hpp) as Python learners.

#include "bindings.hpp"

#include <dpb/baselines/paper_baselines.hpp>

#include <pybind11/stl.h>

#include <cstdint>
#include <functional>
#include <iterator>
#include <utility>

namespace dpb::python {

using namespace pybind11::literals;

namespace {

/// A baseline's settings: the learner's seed, the posterior sampler's schedule, and B (the
/// shortlist of Medoid and DPP).
struct baseline_settings {
  std::uint64_t seed = 0;
  dpb::mcmc_schedule schedule;
  std::optional<Eigen::Index> B;
};

struct baseline_object : learner_object {
  baseline_settings settings;
};

/// The Python class of kinds[K]: a type of its own per baseline (pybind11 registers a type once).
template <std::size_t K>
struct baseline_class : baseline_object {};

using builder = std::function<std::unique_ptr<learner>(const dpb::pair_pool&, const baseline_settings&)>;

template <class L>
std::unique_ptr<learner> boxed(L l) {
  return std::make_unique<learner_model<L, learner>>(std::move(l));
}

struct baseline_kind {
  const char* name;         // the Python class
  const char* description;  // the class's docstring, first part
  bool shortlist;           // takes B
  builder build;
};

Eigen::Index shortlist(const baseline_settings& s) { return s.B.value_or(600); }

const baseline_kind kinds[] = {
    {"Greedy",
     "Greedy (batch active learning): the b candidates of largest volume removal; posterior by adaptive\n"
     "Metropolis with the likelihood min(1, e^z), normalised samples.",
     false,
     [](const dpb::pair_pool& p, const baseline_settings& s) {
       return boxed(dpb::greedy_learner(p, s.seed, {}, {}, dpb::adaptive_metropolis{s.schedule}));
     }},
    {"Medoid",
     "Medoid: the B candidates of largest volume removal clustered by k-medoids into b clusters, the\n"
     "medoids; adaptive Metropolis as Greedy.",
     true,
     [](const dpb::pair_pool& p, const baseline_settings& s) {
       return boxed(dpb::medoid_learner(p, s.seed, dpb::volume_removal{}, dpb::k_medoids{shortlist(s)},
                                        dpb::adaptive_metropolis{s.schedule}));
     }},
    {"DPP",
     "DPP: the B candidates of largest volume removal, then the greedy mode of a k-DPP with quality\n"
     "vr^(1/4); adaptive Metropolis as Greedy.",
     true,
     [](const dpb::pair_pool& p, const baseline_settings& s) {
       return boxed(dpb::dpp_learner(p, s.seed, dpb::volume_removal{}, dpb::greedy_k_dpp{shortlist(s)},
                                     dpb::adaptive_metropolis{s.schedule}));
     }},
    {"Information",
     "Information: the b candidates of largest mutual information between the answer and w;\n"
     "random-walk Metropolis with the logistic likelihood.",
     false,
     [](const dpb::pair_pool& p, const baseline_settings& s) {
       return boxed(dpb::information_learner(p, s.seed, {}, {}, dpb::random_walk_metropolis{s.schedule}));
     }},
    {"MaxRegret",
     "Max Regret: the b best pairs of the posterior samples' optimal trajectories by the regret\n"
     "objective, as queries built outside the pool (indices -1: give the Batch back to tell);\n"
     "random-walk Metropolis with the logistic likelihood.",
     false,
     [](const dpb::pair_pool& p, const baseline_settings& s) {
       return boxed(dpb::max_regret_learner(p, s.seed, dpb::max_regret{}, dpb::top_b{}, dpb::random_walk_metropolis{s.schedule}));
     }},
    {"Random",
     "Random: b distinct uniformly random candidates; θ̂ from adaptive Metropolis as Greedy.", false,
     [](const dpb::pair_pool& p, const baseline_settings& s) {
       return boxed(dpb::random_learner(p, s.seed, {}, {}, dpb::adaptive_metropolis{s.schedule}));
     }},
};

template <std::size_t K>
std::unique_ptr<baseline_class<K>> new_baseline(const baseline_kind& kind, py::object pool, const baseline_settings& s) {
  const std::string name = std::string("dpb.") + kind.name;
  const any_pool p = pool_from(pool, (name + ": pool").c_str());
  const auto* pairs = std::get_if<pair_pool_ptr>(&p);
  if (pairs == nullptr) refuse(name + ": pool", "must be a dpb.PairPool (the baselines ask about pairs of trajectories)");
  if (s.B && !kind.shortlist) refuse(name + ": B", "is given but " + name + " has no shortlist");
  auto self = std::make_unique<baseline_class<K>>();
  self->impl = kind.build(**pairs, s);
  self->pool = std::move(pool);
  self->name = name;
  self->settings = s;
  return self;
}

std::string doc_of(const baseline_kind& kind) {
  std::string d = std::string(kind.description) +
                  "\n\nArgs:\n"
                  "    pool: a dpb.PairPool (the learner keeps its own copy).\n"
                  "    seed: the learner's generator seed; the same seed gives the same batches.\n"
                  "    samples: M, the posterior samples kept per update (the published 100).\n"
                  "    burn_in: Metropolis steps discarded first (the published 1000).\n"
                  "    thin: steps between kept samples (the published 50).\n";
  if (kind.shortlist) d += "    B: the shortlist size (the published 600).\n";
  d += "\nBefore the first answer ``ask`` returns b distinct random candidates.";
  return d;
}

template <std::size_t K>
void bind_baseline(py::module_& m) {
  {
    const baseline_kind& kind = kinds[K];
    using object = baseline_class<K>;
    py::class_<object, learner_object> cls(m, kind.name, doc_of(kind).c_str());
    const baseline_kind* k = &kind;
    auto make = [k](py::object pool, std::uint64_t seed, Eigen::Index samples, Eigen::Index burn_in, Eigen::Index thin,
                    std::optional<Eigen::Index> B) {
      return new_baseline<K>(*k, std::move(pool), baseline_settings{seed, dpb::mcmc_schedule{samples, burn_in, thin}, B});
    };
    cls.def(py::init(make), "pool"_a, "seed"_a = 0, py::kw_only(), "samples"_a = 100, "burn_in"_a = 1000, "thin"_a = 50,
            "B"_a = py::none());
    cls.def_property_readonly(
        "settings",
        [](const object& self) {
          const baseline_settings& s = self.settings;
          return py::dict("seed"_a = s.seed, "samples"_a = s.schedule.samples, "burn_in"_a = s.schedule.burn_in,
                          "thin"_a = s.schedule.thin, "B"_a = s.B);
        },
        "The constructor's arguments, as given (None where a default applies).");
    cls.def(py::pickle(
        [](object& self) {
          const baseline_settings& s = self.settings;
          const std::string state = without_gil(*self.impl, [](learner& l) { return l.save(); });
          return py::make_tuple(self.pool, py::make_tuple(s.seed, s.schedule.samples, s.schedule.burn_in, s.schedule.thin, s.B),
                                py::bytes(state));
        },
        [k](const py::tuple& t) {
          if (t.size() != 3) throw dpb::format_error(std::string("dpb.") + k->name + ": a pickled state of " + std::to_string(t.size()) + " parts, not 3");
          const py::tuple s = t[1].cast<py::tuple>();
          if (s.size() != 5) throw dpb::format_error(std::string("dpb.") + k->name + ": a pickled state with " + std::to_string(s.size()) + " settings, not 5");
          auto self = new_baseline<K>(*k, t[0],
                                   baseline_settings{s[0].cast<std::uint64_t>(),
                                                     dpb::mcmc_schedule{s[1].cast<Eigen::Index>(), s[2].cast<Eigen::Index>(),
                                                                        s[3].cast<Eigen::Index>()},
                                                     s[4].cast<std::optional<Eigen::Index>>()});
          self->impl->load(t[2].cast<std::string>());
          return self;
        }));
    cls.def("__repr__", [k](const object& self) {
      return std::string("dpb.") + k->name + "(seed=" + std::to_string(self.settings.seed) +
             ", d=" + std::to_string(self.impl->dim()) + ", K=" + std::to_string(self.impl->candidates().cols()) +
             ", round=" + std::to_string(self.impl->round()) + ")";
    });
  }
}

template <std::size_t... K>
void bind_all(py::module_& m, std::index_sequence<K...>) {
  (bind_baseline<K>(m), ...);
}

}  // namespace

void bind_baselines(py::module_& m) { bind_all(m, std::make_index_sequence<std::size(kinds)>{}); }

}  // namespace dpb::python
