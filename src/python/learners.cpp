// dpb.Batch, dpb.Learner (ask, tell, theta_hat, save, load: what every learner does) and
// dpb.Bandit, the discounted preference bandit in every composition the library ships.

#include "bindings.hpp"

#include <dpb/baselines/paper_dpb.hpp>

#include <pybind11/stl.h>

#include <cmath>

namespace dpb::python {

using namespace pybind11::literals;

namespace {

/// The queries of `indices` into the learner's pool (as its `ask` returned them).
std::vector<dpb::query> pool_queries(const learner_object& self, const std::vector<Eigen::Index>& indices) {
  const Eigen::MatrixXd& x = self.impl->candidates();
  std::vector<dpb::query> out;
  out.reserve(indices.size());
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const Eigen::Index j = indices[i];
    if (j < 0 || j >= x.cols())
      throw dpb::invalid_argument(self.name + ".tell: indices[" + std::to_string(i) + "] = " + std::to_string(j) +
                                  " is not a candidate of the pool (K = " + std::to_string(x.cols()) +
                                  "); pass the Batch itself for a query built outside the pool");
    dpb::query q;
    q.index = j;
    q.x = x.col(j);
    q.pair = self.impl->pair(j);
    out.push_back(std::move(q));
  }
  return out;
}

template <class F>
py::array_t<double> column(const batch& b, F f) {
  py::array_t<double> out(py::ssize_t(b.queries.size()));
  auto w = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < b.queries.size(); ++i) w(py::ssize_t(i)) = f(b.queries[i]);
  return out;
}

/// A number as Python prints it (0.9, not 0.900000), or None.
std::string optional_text(const std::optional<double>& v) { return v ? py::repr(py::float_(*v)).cast<std::string>() : "None"; }

/// The checks of a Bandit's settings that concern the binding's choice of composition; the
/// library checks the values themselves.
void check_spec(const bandit_spec& s) {
  const std::string who = "dpb.Bandit";
  if (s.link != "logistic" && s.link != "probit")
    refuse(who + ": link", "= '" + s.link + "' must be 'logistic' or 'probit'");
  if (s.discount != "geometric" && s.discount != "none" && s.discount != "sliding_window")
    refuse(who + ": discount", "= '" + s.discount + "' must be 'geometric', 'none' or 'sliding_window'");
  if (s.radius != "theorem1" && s.radius != "design" && s.radius != "constant")
    refuse(who + ": radius", "= '" + s.radius + "' must be 'theorem1', 'design' or 'constant'");
  if (s.gamma && s.discount != "geometric")
    refuse(who + ": gamma", "= " + optional_text(s.gamma) + " is given but discount = '" + s.discount +
                                "' has no gamma (only 'geometric' has)");
  if (s.discount == "sliding_window" && !s.window) refuse(who + ": window", "is required for discount = 'sliding_window'");
  if (s.window && s.discount != "sliding_window")
    refuse(who + ": window", "= " + std::to_string(*s.window) + " is given but discount = '" + s.discount +
                                 "' has no window (only 'sliding_window' has)");
  if (s.radius == "constant" && !s.alpha) refuse(who + ": alpha", "is required for radius = 'constant'");
  if (s.alpha && s.radius != "constant")
    refuse(who + ": alpha", "= " + optional_text(s.alpha) + " is given but radius = '" + s.radius +
                                "' computes alpha_t itself (give alpha_scale to scale it)");
  if (s.alpha_scale && s.radius == "constant")
    refuse(who + ": alpha_scale", "= " + optional_text(s.alpha_scale) + " is given but radius = '" + s.radius +
                                      "' (a constant radius is alpha itself)");
  if (s.rounds && s.radius != "design")
    refuse(who + ": rounds", "= " + std::to_string(*s.rounds) + " is given but radius = '" + s.radius +
                                 "' (only 'design' holds at a number of rounds at once)");
  if (s.rounds && *s.rounds < 1) refuse(who + ": rounds", "= 0 must be >= 1");
  if (s.alpha_scale && (!std::isfinite(*s.alpha_scale) || !(*s.alpha_scale > 0.0)))
    refuse(who + ": alpha_scale", "= " + optional_text(s.alpha_scale) + " must be finite and > 0");
}

struct bandit_object : learner_object {
  bandit_spec spec;
  bandit_learner& bandit() const { return static_cast<bandit_learner&>(*impl); }
};

py::tuple spec_tuple(const bandit_spec& s) {
  return py::make_tuple(s.link, s.discount, s.radius, s.gamma, s.window, s.alpha_scale, s.alpha, s.lambda, s.delta, s.S,
                        s.D, s.c_mu, s.exact_answers, s.first_batch_seed, s.normalise_theta, s.rounds);
}

bandit_spec spec_from(const py::tuple& t) {
  // 15 settings: pickled before `rounds` existed.
  if (t.size() != 15 && t.size() != 16)
    throw dpb::format_error("dpb.Bandit: a pickled state with " + std::to_string(t.size()) + " settings, not 15 or 16");
  bandit_spec s;
  s.link = t[0].cast<std::string>();
  s.discount = t[1].cast<std::string>();
  s.radius = t[2].cast<std::string>();
  s.gamma = t[3].cast<std::optional<double>>();
  s.window = t[4].cast<std::optional<std::size_t>>();
  s.alpha_scale = t[5].cast<std::optional<double>>();
  s.alpha = t[6].cast<std::optional<double>>();
  s.lambda = t[7].cast<double>();
  s.delta = t[8].cast<double>();
  s.S = t[9].cast<double>();
  s.D = t[10].cast<std::optional<double>>();
  s.c_mu = t[11].cast<std::optional<double>>();
  s.exact_answers = t[12].cast<std::optional<std::size_t>>();
  s.first_batch_seed = t[13].cast<std::optional<std::uint64_t>>();
  s.normalise_theta = t[14].cast<bool>();
  if (t.size() == 16) s.rounds = t[15].cast<std::optional<std::size_t>>();
  return s;
}

std::unique_ptr<bandit_object> new_bandit(py::object pool, const bandit_spec& spec) {
  check_spec(spec);
  auto self = std::make_unique<bandit_object>();
  self->impl = make_bandit(spec, pool_from(pool, "dpb.Bandit: pool"));
  self->pool = std::move(pool);
  self->name = "dpb.Bandit";
  self->spec = spec;
  return self;
}

constexpr const char* batch_doc = R"doc(A batch of queries, as a learner's ``ask`` returns it, best first.

Each query shows two trajectories A and B and asks which the person prefers; its vector is
X = Φ_A − Φ_B. Give the batch (or its ``indices``) back to ``tell`` with one label per query.

Attributes (NumPy arrays, copies):
    indices: (b,) int64, each query's candidate index in the pool; -1 for a query a learner built
        outside the pool (Max Regret's).
    pairs: (b, 2) int64, the trajectories (A, B) of each query; -1 where the pool has no pairs
        (a FixedPool).
    x: (b, d) float64, the query vectors X, one per row.
    score: (b,) the value each query was ranked by: for DPB eq. (4), exploit + explore.
    exploit: (b,) |Xᵀθ̂| for DPB; the score for a baseline.
    explore: (b,) α_t ‖X‖_{V_t⁻¹} for DPB; 0 for a baseline.
)doc";

constexpr const char* learner_doc = R"doc(What every dpb learner does: ``ask``, ``tell``, ``theta_hat``, ``save``, ``load``.

The base class of dpb.Bandit and the six baselines; not constructed directly. A learner may be
called from several threads: its calls run one at a time, with the GIL released during the work.
)doc";

constexpr const char* bandit_doc = R"doc(The discounted preference bandit (Algorithm 1 of Kim et al. 2024).

``ask(b)`` picks the b candidates with the largest absolute upper confidence bound of eq. (4),
|Xᵀθ̂| + α_t ‖X‖_{V_t⁻¹}; ``tell`` adds each answer as one round to V_t and re-solves the
discounted, constrained maximum-likelihood problem of eq. (5). Each composition of policies is a
compiled ``dpb::preference_bandit`` chosen at construction.

Args:
    pool: a dpb.PairPool or dpb.FixedPool (the learner keeps its own copy).
    link: 'logistic' (the paper's μ) or 'probit'.
    discount: 'geometric' (weight γ^age, the paper's), 'none' (every answer weighs 1), or
        'sliding_window' (the newest ``window`` answers weigh 1).
    radius: 'theorem1' (α_t of Theorem 1, times ``alpha_scale``), 'design' (α★_t of
        dpb::design_radius, valid at ``rounds`` rounds at once, times ``alpha_scale``;
        proofs/design_radius.md) or 'constant' (α_t = ``alpha``).
    gamma: γ ∈ (0, 1) of 'geometric'; default 0.99. Refused with another discount.
    window: W ≥ 1 of 'sliding_window'; required there, refused otherwise.
    alpha_scale: the factor on the radius; with 'theorem1' default 0.5, the published experiments'
        width (1 gives Theorem 1 itself); with 'design' default 1. Refused with radius='constant'.
    rounds: with radius='design', the number of rounds n the bound must hold at simultaneously
        (δ/n each; e.g. the number of asks of a run); default 1. Refused with another radius.
    alpha: α of radius='constant'; required there, refused otherwise.
    lam: λ > 0, the regulariser of eq. (5) and V_0 = λI.
    delta: δ ∈ (0, 1) of Theorem 1 (the published 0.7 by default).
    S: the bound ‖θ*‖ ≤ S and the constraint of eq. (5).
    D: the bound ‖X‖ ≤ D in α_t; default the largest ‖X‖ of the pool.
    c_mu: c_μ of Definition 1 in α_t; default the link's smallest slope on [−S·D, S·D].
    exact_answers: how many of the newest answers eq. (5) sums one by one (older ones enter through
        a second-order model); default: until γ^age < 1e-4 (docs/theory.md).
    first_batch_seed: when given, the first batch is b distinct random candidates drawn from this
        seed (as the baselines' first batch), not eq. (4) at θ̂ = 0; the published code starts so.
    normalise_theta: rescale θ̂ to unit norm after every solve (what ``theta_hat`` returns and
        eq. (4) ranks with), as the published code does.

Raises:
    dpb.InvalidArgument: a setting out of range, named with its value.

Example:
    >>> pool = dpb.PairPool.halves(phi)           # phi: (N, d), one trajectory per row
    >>> bandit = dpb.Bandit(pool, gamma=0.99)
    >>> batch = bandit.ask(10)
    >>> bandit.tell(batch, labels)                # labels[i] = 1: A preferred, 0: B
    >>> bandit.theta_hat
)doc";

}  // namespace

std::unique_ptr<bandit_learner> make_bandit(const bandit_spec& spec, const any_pool& pool) {
  if (spec.link == "probit") return make_probit_bandit(spec, pool);
  return make_logistic_bandit(spec, pool);
}

void bind_learners(py::module_& m) {
  py::class_<batch>(m, "Batch", batch_doc)
      .def("__len__", [](const batch& b) { return b.queries.size(); })
      .def_property_readonly("indices",
                             [](const batch& b) {
                               py::array_t<std::int64_t> out(py::ssize_t(b.queries.size()));
                               auto w = out.mutable_unchecked<1>();
                               for (std::size_t i = 0; i < b.queries.size(); ++i) w(py::ssize_t(i)) = b.queries[i].index;
                               return out;
                             },
                             "(b,) int64: each query's candidate index in the pool; -1 for a query built outside it.")
      .def_property_readonly("pairs",
                             [](const batch& b) {
                               py::array_t<std::int64_t> out({py::ssize_t(b.queries.size()), py::ssize_t(2)});
                               auto w = out.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < b.queries.size(); ++i) {
                                 const auto& p = b.queries[i].pair;
                                 w(py::ssize_t(i), 0) = p ? p->a : -1;
                                 w(py::ssize_t(i), 1) = p ? p->b : -1;
                               }
                               return out;
                             },
                             "(b, 2) int64: the trajectories (A, B) of each query; -1 where the pool has no pairs.")
      .def_property_readonly("x",
                             [](const batch& b) {
                               const py::ssize_t d = b.queries.empty() ? 0 : py::ssize_t(b.queries.front().x.size());
                               py::array_t<double> out({py::ssize_t(b.queries.size()), d});
                               auto w = out.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < b.queries.size(); ++i)
                                 for (py::ssize_t k = 0; k < d; ++k) w(py::ssize_t(i), k) = b.queries[i].x(k);
                               return out;
                             },
                             "(b, d) float64: the query vectors X = Φ_A − Φ_B, one per row.")
      .def_property_readonly("score", [](const batch& b) { return column(b, [](const dpb::query& q) { return q.score; }); },
                             "(b,) float64: the value each query was ranked by (DPB: eq. (4), exploit + explore).")
      .def_property_readonly("exploit",
                             [](const batch& b) { return column(b, [](const dpb::query& q) { return q.exploit; }); },
                             "(b,) float64: |Xᵀθ̂| for DPB; the score for a baseline.")
      .def_property_readonly("explore",
                             [](const batch& b) { return column(b, [](const dpb::query& q) { return q.explore; }); },
                             "(b,) float64: α_t ‖X‖_{V_t⁻¹} for DPB; 0 for a baseline.")
      .def("__repr__", [](const batch& b) { return "<dpb.Batch of " + std::to_string(b.queries.size()) + " queries>"; });

  py::class_<learner_object>(m, "Learner", learner_doc)
      .def(
          "ask",
          [](learner_object& self, Eigen::Index b) {
            return batch{without_gil(*self.impl, [b](learner& l) { return l.ask(b); })};
          },
          "b"_a,
          R"doc(The next b queries (a dpb.Batch), best first. Raises dpb.InvalidArgument unless 1 ≤ b ≤ K.
If it raises, the learner is as it was.)doc")
      .def(
          "tell",
          [](learner_object& self, py::handle queries, py::handle labels) {
            std::vector<dpb::query> qs = py::isinstance<batch>(queries)
                                             ? queries.cast<const batch&>().queries
                                             : pool_queries(self, index_vector(queries, (self.name + ".tell: indices").c_str()));
            const std::vector<int> ls = label_vector(labels, (self.name + ".tell: labels").c_str());
            without_gil(*self.impl, [&](learner& l) { l.tell(qs, ls); });
          },
          "queries"_a, "labels"_a,
          R"doc(Adds the person's answers: ``queries`` is the dpb.Batch that ``ask`` returned, or its
candidate indices (an integer array); ``labels[i]`` is 1 if the person preferred A of query i, 0 if
B. Each answer is one round. Raises dpb.InvalidArgument for a count mismatch, an index outside the
pool, a label other than 0 or 1; if it raises, the learner is as it was.)doc")
      .def_property_readonly(
          "theta_hat",
          [](learner_object& self) {
            return to_numpy(without_gil(*self.impl, [](learner& l) { return Eigen::VectorXd(l.theta_hat()); }));
          },
          "The current estimate θ̂ of the person's weights, (d,) float64 (a copy); 0 before any answer.")
      .def_property_readonly(
          "round", [](learner_object& self) { return without_gil(*self.impl, [](learner& l) { return l.round(); }); },
          "t, the number of answers told so far.")
      .def_property_readonly("dim", [](const learner_object& self) { return self.impl->dim(); }, "d, the dimension of θ.")
      .def_property_readonly("pool", [](const learner_object& self) { return self.pool; },
                             "The pool the learner was built on (it holds a copy of it).")
      .def(
          "save",
          [](learner_object& self) {
            return py::bytes(without_gil(*self.impl, [](learner& l) { return l.save(); }));
          },
          R"doc(The learner's whole state in the library's format (docs/formats/state.md), as bytes;
the same bytes a C++ ``dpb::save`` writes.)doc")
      .def(
          "load",
          [](learner_object& self, const py::bytes& state) {
            const std::string s = state;
            without_gil(*self.impl, [&](learner& l) { l.load(s); });
          },
          "state"_a,
          R"doc(Restores a state that ``save`` wrote (here or in C++) for a learner of the same class, settings and
pool; it then continues bit-identically. Raises dpb.FormatError for damaged or foreign bytes and
dpb.InvalidArgument for a state of other settings; on any error the learner is unchanged.)doc");

  py::class_<bandit_object, learner_object>(m, "Bandit", bandit_doc)
      .def(py::init([](py::object pool, std::string link, std::string discount, std::string radius,
                       std::optional<double> gamma, std::optional<std::size_t> window, std::optional<double> alpha_scale,
                       std::optional<double> alpha, double lam, double delta, double S, std::optional<double> D,
                       std::optional<double> c_mu, std::optional<std::size_t> exact_answers,
                       std::optional<std::uint64_t> first_batch_seed, bool normalise_theta,
                       std::optional<std::size_t> rounds) {
             return new_bandit(std::move(pool), bandit_spec{std::move(link), std::move(discount), std::move(radius), gamma,
                                                            window, alpha_scale, alpha, lam, delta, S, D, c_mu,
                                                            exact_answers, first_batch_seed, normalise_theta, rounds});
           }),
           "pool"_a, py::kw_only(), "link"_a = "logistic", "discount"_a = "geometric", "radius"_a = "theorem1",
           "gamma"_a = py::none(), "window"_a = py::none(), "alpha_scale"_a = py::none(), "alpha"_a = py::none(),
           "lam"_a = 1.0, "delta"_a = 0.7, "S"_a = 1.0, "D"_a = py::none(), "c_mu"_a = py::none(),
           "exact_answers"_a = py::none(), "first_batch_seed"_a = py::none(), "normalise_theta"_a = false,
           "rounds"_a = py::none())
      .def_property_readonly(
          "alpha", [](bandit_object& self) { return without_gil(*self.impl, [&](learner&) { return self.bandit().alpha(); }); },
          "α_t, the width of eq. (4) at the current round (the radius's value, scaled).")
      .def_property_readonly(
          "design",
          [](bandit_object& self) {
            const Eigen::MatrixXd v = without_gil(*self.impl, [&](learner&) { return self.bandit().design(); });
            return rows_to_numpy(v);
          },
          "V_t = Σ w(age) X Xᵀ + λI, (d, d) float64 (a copy).")
      .def_property_readonly("c_mu", [](const bandit_object& self) { return self.bandit().c_mu(); }, "c_μ used in α_t.")
      .def_property_readonly("D", [](const bandit_object& self) { return self.bandit().D(); }, "D used in α_t.")
      .def_property_readonly(
          "multiplier",
          [](bandit_object& self) { return without_gil(*self.impl, [&](learner&) { return self.bandit().multiplier(); }); },
          "The KKT multiplier of ‖θ‖ ≤ S at the last solve of eq. (5) (0 inside the ball).")
      .def_property_readonly("effective_memory", [](const bandit_object& self) { return self.bandit().effective_memory(); },
                             "N(γ) of Definition 2: how many answers the discount effectively keeps.")
      .def_property_readonly("exact_answers", [](const bandit_object& self) { return self.bandit().exact_answers(); },
                             "How many of the newest answers eq. (5) sums one by one.")
      .def_property_readonly(
          "settings",
          [](const bandit_object& self) {
            const bandit_spec& s = self.spec;
            return py::dict("link"_a = s.link, "discount"_a = s.discount, "radius"_a = s.radius, "gamma"_a = s.gamma,
                            "window"_a = s.window, "alpha_scale"_a = s.alpha_scale, "alpha"_a = s.alpha, "lam"_a = s.lambda,
                            "delta"_a = s.delta, "S"_a = s.S, "D"_a = s.D, "c_mu"_a = s.c_mu,
                            "exact_answers"_a = s.exact_answers, "first_batch_seed"_a = s.first_batch_seed,
                            "normalise_theta"_a = s.normalise_theta, "rounds"_a = s.rounds);
          },
          "The constructor's keyword arguments, as given (None where a default applies).")
      .def(py::pickle(
          [](bandit_object& self) {
            const std::string state = without_gil(*self.impl, [](learner& l) { return l.save(); });
            return py::make_tuple(self.pool, spec_tuple(self.spec), py::bytes(state));
          },
          [](const py::tuple& t) {
            if (t.size() != 3) throw dpb::format_error("dpb.Bandit: a pickled state of " + std::to_string(t.size()) + " parts, not 3");
            auto self = new_bandit(t[0], spec_from(t[1].cast<py::tuple>()));
            self->impl->load(t[2].cast<std::string>());
            return self;
          }))
      .def("__repr__", [](const bandit_object& self) {
        const bandit_spec& s = self.spec;
        return "dpb.Bandit(link='" + s.link + "', discount='" + s.discount + "', radius='" + s.radius +
               "', d=" + std::to_string(self.impl->dim()) + ", K=" + std::to_string(self.impl->candidates().cols()) +
               ", round=" + std::to_string(self.impl->round()) + ")";
      });

  m.def(
      "paper_dpb",
      [](py::object pool) {
        bandit_spec s;
        const dpb::paper_dpb_settings paper;
        s.gamma = paper.gamma;
        s.alpha_scale = paper.alpha_scale;
        s.lambda = paper.lambda;
        s.delta = paper.delta;
        s.S = paper.S;
        s.D = paper.D;
        s.c_mu = paper.c_mu;
        if (!std::holds_alternative<pair_pool_ptr>(pool_from(pool, "dpb.paper_dpb: pool")))
          refuse("dpb.paper_dpb: pool", "must be a dpb.PairPool (the paper's DPB asks about pairs of trajectories)");
        return new_bandit(std::move(pool), s);
      },
      "pool"_a,
      R"doc(The paper's DPB with the published settings: a dpb.Bandit with the logistic link, the geometric
discount γ = 0.99, half of Theorem 1's width, λ = 1, δ = 0.7, S = 1, D = 1.4, c_μ = 0.2 (the C++
``dpb::make_paper_dpb``). ``pool`` must be a dpb.PairPool.)doc");
}

learner& learner_of(const py::handle& object, const char* name) {
  if (!py::isinstance<learner_object>(object)) refuse(name, "must be a dpb learner (dpb.Bandit or a baseline)");
  return *object.cast<learner_object&>().impl;
}

}  // namespace dpb::python
