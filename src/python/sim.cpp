// The simulation layer (dpb/sim): scenarios, simulated people, the metrics, run_experiment.

#include "bindings.hpp"

#include <dpb/sim/metrics.hpp>
#include <dpb/sim/random.hpp>

#include <pybind11/stl.h>

#include <random>

namespace dpb::python {

using namespace pybind11::literals;

namespace {

struct simulated_user_object : user_handle {
  simulated_user_object(any_user_value v, std::uint64_t s, std::string l)
      : user_handle(std::move(v)), seed(s), link(std::move(l)) {}
  std::uint64_t seed;
  std::string link;
};
struct noiseless_user_object : user_handle {
  noiseless_user_object() : user_handle(dpb::sim::noiseless_user{}) {}
};

/// θ*_1 … θ*_T of a scenario as a (T, d) array.
template <class S>
py::array_t<double> all_thetas(const S& s) {
  Eigen::MatrixXd m(s.dim(), Eigen::Index(s.rounds()));
  for (std::size_t t = 1; t <= s.rounds(); ++t) m.col(Eigen::Index(t - 1)) = s.theta(t);
  return rows_to_numpy(m);
}

template <class S>
void scenario_methods(py::class_<S>& c) {
  c.def(
       "theta", [](const S& s, std::size_t t) {
         if (t < 1) refuse("theta: t", "= 0 but rounds count from 1");
         return to_numpy(s.theta(t));
       },
       "t"_a, "θ*_t, (d,) float64, for round t ≥ 1 (rounds past the end keep the last value).")
      .def_property_readonly("rounds", &S::rounds, "T, the scenario's length.")
      .def_property_readonly("change_points", &S::change_points, "The rounds c after which θ* changes, ascending.")
      .def_property_readonly("dim", &S::dim, "d.")
      .def_property_readonly("thetas", &all_thetas<S>, "θ*_1 … θ*_T as a (T, d) array.");
}

std::vector<Eigen::VectorXd> row_vectors(const py::handle& value, const char* name) {
  const Eigen::MatrixXd m = rows_matrix(value, name);
  std::vector<Eigen::VectorXd> out;
  for (Eigen::Index j = 0; j < m.cols(); ++j) out.emplace_back(m.col(j));
  return out;
}

any_scenario scenario_from(const py::handle& s) {
  if (py::isinstance<dpb::sim::static_scenario>(s)) return {s.cast<dpb::sim::static_scenario>()};
  if (py::isinstance<dpb::sim::abrupt_scenario>(s)) return {s.cast<dpb::sim::abrupt_scenario>()};
  if (py::isinstance<dpb::sim::smooth_scenario>(s)) return {s.cast<dpb::sim::smooth_scenario>()};
  refuse("dpb.run_experiment: scenario", "must be a dpb.StaticScenario, AbruptScenario or SmoothScenario");
}

py::dict records_dict(const std::vector<dpb::sim::round_record>& records) {
  const auto n = py::ssize_t(records.size());
  py::array_t<std::int64_t> round(n);
  py::array_t<double> cosine(n), simple(n), cumulative(n), linear(n);
  auto r = round.mutable_unchecked<1>();
  auto c = cosine.mutable_unchecked<1>();
  auto s = simple.mutable_unchecked<1>();
  auto q = cumulative.mutable_unchecked<1>();
  auto l = linear.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& x = records[std::size_t(i)];
    r(i) = std::int64_t(x.round);
    c(i) = x.cosine;
    s(i) = x.simple_regret;
    q(i) = x.cumulative_regret;
    l(i) = x.linear_regret;
  }
  return py::dict("round"_a = round, "cosine"_a = cosine, "simple_regret"_a = simple, "cumulative_regret"_a = cumulative,
                  "linear_regret"_a = linear);
}

constexpr const char* run_doc = R"doc(Runs a learner for T rounds against a simulated person, as the paper's experiments do.

Each batch asks b queries; the person answers query s under θ*_s of the scenario; the learner is
told the batch. The metrics of every round t = 1 … T: m_CS (cosine between θ̂ and θ*_t), m_SR (the
simple regret over the trajectory set) and m_CR (the cumulative regret of eq. (6) against the
best candidate). The C++ ``dpb::sim::run_experiment``.

Args:
    learner: a dpb.Bandit or a baseline.
    scenario: a dpb.StaticScenario, AbruptScenario or SmoothScenario.
    user: a dpb.SimulatedUser or dpb.NoiselessUser (its generator advances).
    rounds: T; default the scenario's length.
    batch: b, queries per ask (the last batch is shortened to end at T).
    link: the μ of the regret (eq. (6)): 'logistic' or 'probit'.
    trajectories: (N, d) set for m_SR; default the learner's PairPool's trajectories (required
        for a FixedPool).
    candidates: (K, d) set for m_CR's best query; default the learner's pool's candidates.

Returns:
    dict of NumPy arrays of length T: 'round', 'cosine', 'simple_regret', 'cumulative_regret'
    (m_CR of eq. (6)) and 'linear_regret' (the same sum of |X*ᵀθ*| − |Xᵀθ*|, the m_CR of the
    published experiment code); ``pandas.DataFrame(result)`` makes a table of it.
)doc";

}  // namespace

void bind_sim(py::module_& m) {
  py::class_<dpb::sim::static_scenario> stat(m, "StaticScenario",
                                              "θ*_t = theta for every round t ≤ T (the paper's §7.3 sanity check).");
  stat.def(py::init([](py::handle theta, std::size_t rounds) {
             return dpb::sim::static_scenario(real_vector(theta, "dpb.StaticScenario: theta"), rounds);
           }),
           "theta"_a, "rounds"_a);
  scenario_methods(stat);

  py::class_<dpb::sim::abrupt_scenario> abrupt(
      m, "AbruptScenario",
      "Piecewise-constant θ*: thetas[k] for c_k < t ≤ c_(k+1), with the change points c_1 < … < T (the paper's §7.2).\n\n"
      "Args:\n    thetas: (P, d) array, the P parameters in order.\n    change_points: P − 1 increasing rounds in [1, T).\n"
      "    rounds: T.");
  abrupt
      .def(py::init([](py::handle thetas, std::vector<std::size_t> change_points, std::size_t rounds) {
             return dpb::sim::abrupt_scenario(row_vectors(thetas, "dpb.AbruptScenario: thetas"), std::move(change_points), rounds);
           }),
           "thetas"_a, "change_points"_a, "rounds"_a)
      .def_static(
          "random",
          [](Eigen::Index d, std::uint64_t seed, std::vector<double> jumps, std::vector<std::size_t> change_points,
             std::size_t rounds) {
            std::mt19937_64 rng(seed);
            return dpb::sim::abrupt_scenario::random(d, rng, jumps, std::move(change_points), rounds);
          },
          "d"_a, "seed"_a, "jumps"_a, "change_points"_a, "rounds"_a,
          "The paper's abrupt scenario: θ_1 uniform on the unit sphere, each next one at distance jumps[k] on\n"
          "the sphere, drawn from std::mt19937_64(seed) as the C++ AbruptScenario::random. The paper's Driver\n"
          "jumps are 1.267 and 1.775.");
  scenario_methods(abrupt);

  py::class_<dpb::sim::smooth_scenario> smooth(
      m, "SmoothScenario",
      "θ* walks in equal steps from theta1 to theta2 (the paper's §7.1): `points` normalised points on the\n"
      "segment, each held for `hold` rounds, the last for `tail` rounds; the paper's 10, 30, 120 give\n"
      "T = 390 and nine changes.");
  smooth
      .def(py::init([](py::handle theta1, py::handle theta2, std::size_t points, std::size_t hold, std::size_t tail) {
             return dpb::sim::smooth_scenario(real_vector(theta1, "dpb.SmoothScenario: theta1"),
                                              real_vector(theta2, "dpb.SmoothScenario: theta2"), points, hold, tail);
           }),
           "theta1"_a, "theta2"_a, "points"_a = 10, "hold"_a = 30, "tail"_a = 120)
      .def_static(
          "random",
          [](Eigen::Index d, std::uint64_t seed, std::size_t points, std::size_t hold, std::size_t tail) {
            std::mt19937_64 rng(seed);
            return dpb::sim::smooth_scenario::random(d, rng, points, hold, tail);
          },
          "d"_a, "seed"_a, "points"_a = 10, "hold"_a = 30, "tail"_a = 120,
          "θ₁*, θ₂* uniform on the unit sphere of R^d from std::mt19937_64(seed), as the C++\n"
          "SmoothScenario::random (the reproduction seeds it with derive_seed('scenario/<env>', seed)).")
      .def_property_readonly("points", [](const dpb::sim::smooth_scenario& s) {
        Eigen::MatrixXd p(s.dim(), Eigen::Index(s.points().size()));
        for (std::size_t k = 0; k < s.points().size(); ++k) p.col(Eigen::Index(k)) = s.points()[k];
        return rows_to_numpy(p);
      }, "The P unit-norm points, (P, d).");
  scenario_methods(smooth);

  py::class_<user_handle>(m, "User", "A simulated person (dpb.SimulatedUser or dpb.NoiselessUser).")
      .def(
          "answer",
          [](user_handle& u, py::handle x, py::handle theta) {
            const Eigen::VectorXd xv = real_vector(x, "answer: x");
            const Eigen::VectorXd tv = real_vector(theta, "answer: theta", xv.size());
            py::gil_scoped_release release;
            const std::lock_guard lock(u.mutex);
            return u.answer(xv, tv);
          },
          "x"_a, "theta"_a, "The label of query X under θ*: 1 if A is preferred, 0 if B.");

  py::class_<simulated_user_object, user_handle>(
      m, "SimulatedUser",
      "Answers A with probability μ(Xᵀθ*) (eq. (3)) from its own std::mt19937_64(seed), as the C++\n"
      "dpb::sim::simulated_user; link 'logistic' or 'probit'.")
      .def(py::init([](std::uint64_t seed, const std::string& link) {
             if (link == "logistic")
               return std::make_unique<simulated_user_object>(dpb::sim::simulated_user<dpb::logistic_link>(seed), seed, link);
             if (link != "probit") refuse("dpb.SimulatedUser: link", "= '" + link + "' must be 'logistic' or 'probit'");
             return std::make_unique<simulated_user_object>(dpb::sim::simulated_user<dpb::probit_link>(seed), seed, link);
           }),
           "seed"_a, "link"_a = "logistic")
      .def("__repr__", [](const simulated_user_object& u) {
        return "dpb.SimulatedUser(seed=" + std::to_string(u.seed) + ", link='" + u.link + "')";
      });

  py::class_<noiseless_user_object, user_handle>(m, "NoiselessUser",
                                                 "Always prefers the better trajectory: 1 exactly when Xᵀθ* > 0.")
      .def(py::init([] { return std::make_unique<noiseless_user_object>(); }));

  m.def(
      "run_experiment",
      [](py::handle learner_object, py::handle scenario, user_handle& user, std::size_t rounds, Eigen::Index batch,
         const std::string& link, py::handle trajectories, py::handle candidates) {
        learner& l = learner_of(learner_object, "dpb.run_experiment: learner");
        const any_scenario s = scenario_from(scenario);
        std::optional<Eigen::MatrixXd> phi, x;
        if (!trajectories.is_none()) phi = rows_matrix(trajectories, "dpb.run_experiment: trajectories");
        else if (l.trajectories() == nullptr)
          refuse("dpb.run_experiment: trajectories", "is required for a learner on a dpb.FixedPool (m_SR needs a trajectory set)");
        if (!candidates.is_none()) x = rows_matrix(candidates, "dpb.run_experiment: candidates");
        if (link != "logistic" && link != "probit")
          refuse("dpb.run_experiment: link", "= '" + link + "' must be 'logistic' or 'probit'");
        std::vector<dpb::sim::round_record> records;
        {
          py::gil_scoped_release release;
          const std::lock_guard learner_lock(l.mutex);
          const std::lock_guard user_lock(user.mutex);
          learner_ref ref{l};
          const Eigen::MatrixXd& t = phi ? *phi : *l.trajectories();
          const Eigen::MatrixXd& c = x ? *x : l.candidates();
          const dpb::sim::experiment_options options{rounds, batch};
          if (link == "probit")
            records = dpb::sim::run_experiment(ref, s, user, t, c, options, dpb::probit_link{});
          else
            records = dpb::sim::run_experiment(ref, s, user, t, c, options, dpb::logistic_link{});
        }
        return records_dict(records);
      },
      "learner"_a, "scenario"_a, "user"_a, py::kw_only(), "rounds"_a = 0, "batch"_a = 10, "link"_a = "logistic",
      "trajectories"_a = py::none(), "candidates"_a = py::none(), run_doc);

  m.def(
      "cosine_similarity",
      [](py::handle a, py::handle b) {
        return dpb::sim::cosine_similarity(real_vector(a, "cosine_similarity: theta_hat"),
                                           real_vector(b, "cosine_similarity: theta_star"));
      },
      "theta_hat"_a, "theta_star"_a, "m_CS = θ̂ᵀθ* / (‖θ̂‖ ‖θ*‖); 0 when either is 0.");
  m.def(
      "best_trajectory",
      [](py::handle phi, py::handle theta) {
        return dpb::sim::best_trajectory(rows_matrix(phi, "best_trajectory: features"), real_vector(theta, "best_trajectory: theta"));
      },
      "features"_a, "theta"_a, "The row j of features ((N, d)) maximising Φ_jᵀθ; the lowest index wins a tie.");
  m.def(
      "simple_regret",
      [](py::handle phi, py::handle hat, py::handle star) {
        return dpb::sim::simple_regret(rows_matrix(phi, "simple_regret: features"), real_vector(hat, "simple_regret: theta_hat"),
                                       real_vector(star, "simple_regret: theta_star"));
      },
      "features"_a, "theta_hat"_a, "theta_star"_a,
      "m_SR = Φ(ξ*)ᵀθ* − Φ(ξ̂)ᵀθ* over the trajectory set features ((N, d)).");
  m.def(
      "best_query_value",
      [](py::handle x, py::handle star) {
        return dpb::sim::best_query_value(rows_matrix(x, "best_query_value: candidates"),
                                          real_vector(star, "best_query_value: theta_star"));
      },
      "candidates"_a, "theta_star"_a, "max |Xᵀθ*| over the candidates ((K, d)): the best query of eq. (6).");
  m.def(
      "query_regret",
      [](double best, py::handle x, py::handle star, const std::string& link) {
        const Eigen::VectorXd xv = real_vector(x, "query_regret: x");
        const Eigen::VectorXd sv = real_vector(star, "query_regret: theta_star");
        if (link == "probit") return dpb::sim::query_regret(best, xv, sv, dpb::probit_link{});
        if (link != "logistic") refuse("query_regret: link", "= '" + link + "' must be 'logistic' or 'probit'");
        return dpb::sim::query_regret(best, xv, sv, dpb::logistic_link{});
      },
      "best"_a, "x"_a, "theta_star"_a, "link"_a = "logistic",
      "One term of eq. (6): μ(best) − μ(|Xᵀθ*|), best from best_query_value.");
  m.def(
      "derive_seed", [](const std::string& label, std::uint64_t seed) { return dpb::sim::derive_seed(label, seed); },
      "label"_a, "seed"_a,
      "The seed of the generator named label for run seed, as the reproduction derives every cell's seeds.");
}

}  // namespace dpb::python
