#pragma once
// What the translation units of the module `dpb._dpb` share: the NumPy conversions, the learners
// behind one interface (so a Python class can hold any compiled composition), and the bind_*
// functions that module.cpp calls.

#include <dpb/core/error.hpp>
#include <dpb/core/fixed_pool.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/probit_link.hpp>
#include <dpb/core/query.hpp>
#include <dpb/io/learner_state.hpp>
#include <dpb/sim/abrupt_scenario.hpp>
#include <dpb/sim/experiment.hpp>
#include <dpb/sim/noiseless_user.hpp>
#include <dpb/sim/simulated_user.hpp>
#include <dpb/sim/smooth_scenario.hpp>
#include <dpb/sim/static_scenario.hpp>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace dpb::python {

namespace py = pybind11;

// ---------------------------------------------------------------------------------------------
// NumPy in and out (arrays.cpp). Python's convention is one vector per row: an (n, d) array is
// n vectors of dimension d, which in memory (C order) is exactly the library's d×n column-major
// matrix.

/// The (n, d) array `value` as the d×n matrix of its rows. Reads the buffer in place when it
/// holds float64 (either memory order, any positive strides); another real dtype that float64
/// holds exactly (float16/32, integers of up to 32 bits; 64-bit integers when every value has
/// |v| ≤ 2⁵³) is converted first. Refuses (ValueError naming `name`) any other dtype, another
/// number of dimensions and other than `d` columns when `d` is given; the library checks the
/// values themselves.
Eigen::MatrixXd rows_matrix(const py::handle& value, const char* name, std::optional<Eigen::Index> d = {});

/// The 1-D array `value` of real numbers (the same dtype rules), of size `size` when given.
Eigen::VectorXd real_vector(const py::handle& value, const char* name, std::optional<Eigen::Index> size = {});

/// A 1-D array of integers (any integer dtype; a float array is refused).
std::vector<Eigen::Index> index_vector(const py::handle& value, const char* name);

/// A 1-D array of labels, each 0 or 1 (integers or booleans).
std::vector<int> label_vector(const py::handle& value, const char* name);

/// Copies into new NumPy arrays.
py::array_t<double> to_numpy(const Eigen::VectorXd& v);
py::array_t<double> rows_to_numpy(const Eigen::MatrixXd& m);  // d×n → (n, d)

/// A read-only (n, d) view of the d×n matrix `m`, kept alive by `owner`.
py::array_t<double> rows_view(const Eigen::MatrixXd& m, py::handle owner);

/// Raises dpb.InvalidArgument("<name> <what>"); `name` says where and which argument, e.g.
/// "dpb.PairPool.halves: phi".
[[noreturn]] void refuse(const std::string& name, const std::string& what);

// ---------------------------------------------------------------------------------------------
// Pools: Python holds the library's pools through shared pointers; a learner copies the pool it
// is built on (the library's learners own their pools).

using pair_pool_ptr = std::shared_ptr<dpb::pair_pool>;
using fixed_pool_ptr = std::shared_ptr<dpb::fixed_pool>;
using any_pool = std::variant<pair_pool_ptr, fixed_pool_ptr>;

/// `pool` (a dpb.PairPool or dpb.FixedPool) or ValueError naming `name`.
any_pool pool_from(const py::handle& pool, const char* name);

// ---------------------------------------------------------------------------------------------
// Scenarios and simulated people as run_experiment takes them from Python.

using any_scenario_value = std::variant<dpb::sim::static_scenario, dpb::sim::abrupt_scenario, dpb::sim::smooth_scenario>;

/// Any of the library's scenarios, behind the `dpb::sim::scenario` concept.
struct any_scenario {
  static constexpr std::string_view name = "python";
  any_scenario_value value;
  const Eigen::VectorXd& theta(std::size_t t) const {
    return std::visit([t](const auto& s) -> const Eigen::VectorXd& { return s.theta(t); }, value);
  }
  std::size_t rounds() const {
    return std::visit([](const auto& s) { return s.rounds(); }, value);
  }
  std::vector<std::size_t> change_points() const {
    return std::visit([](const auto& s) { return s.change_points(); }, value);
  }
  Eigen::Index dim() const {
    return std::visit([](const auto& s) { return s.dim(); }, value);
  }
};

using any_user_value =
    std::variant<dpb::sim::simulated_user<dpb::logistic_link>, dpb::sim::simulated_user<dpb::probit_link>,
                 dpb::sim::noiseless_user>;

/// A simulated person as Python holds it; answers lock it, so one person is never asked from two
/// threads at once.
struct user_handle {
  explicit user_handle(any_user_value v) : value(std::move(v)) {}
  virtual ~user_handle() = default;
  any_user_value value;
  std::mutex mutex;
  int answer(const Eigen::VectorXd& x, const Eigen::VectorXd& theta) {
    return std::visit([&](auto& u) { return u.answer(x, theta); }, value);
  }
};

// ---------------------------------------------------------------------------------------------
// Learners behind one interface.

/// What every learner of the module does: the `preference_learner` calls, the library's state
/// format, and the experiment loop (run here so that the learner's own type drives it).
class learner {
 public:
  virtual ~learner() = default;
  virtual std::vector<dpb::query> ask(Eigen::Index b) = 0;
  virtual void tell(std::span<const dpb::query> queries, std::span<const int> labels) = 0;
  virtual const Eigen::VectorXd& theta_hat() const = 0;
  virtual Eigen::Index dim() const = 0;
  virtual std::size_t round() const = 0;
  virtual std::string save() const = 0;
  virtual void load(const std::string& state) = 0;
  /// The pool's candidates X (d×K), and for a pair pool its pair j and trajectory set Φ.
  virtual const Eigen::MatrixXd& candidates() const = 0;
  virtual std::optional<dpb::trajectory_pair> pair(Eigen::Index j) const = 0;
  virtual const Eigen::MatrixXd* trajectories() const = 0;

  /// Calls are serialised: Python may call one learner from several threads (the GIL is released
  /// during the work).
  std::mutex mutex;
};

/// The DPB learner's extra state (dpb::preference_bandit).
class bandit_learner : public learner {
 public:
  virtual double alpha() const = 0;
  virtual const Eigen::MatrixXd& design() const = 0;
  virtual double c_mu() const = 0;
  virtual double D() const = 0;
  virtual double multiplier() const = 0;
  virtual std::size_t effective_memory() const = 0;
  virtual std::size_t exact_answers() const = 0;
};

/// Adapts a `learner&` to the `preference_learner` concept for dpb::sim::run_experiment.
struct learner_ref {
  learner& self;
  std::vector<dpb::query> ask(Eigen::Index b) { return self.ask(b); }
  void tell(std::span<const dpb::query> q, std::span<const int> l) { self.tell(q, l); }
  const Eigen::VectorXd& theta_hat() const { return self.theta_hat(); }
  Eigen::Index dim() const { return self.dim(); }
  std::size_t round() const { return self.round(); }
};

/// How a dpb.Bandit is composed; kept so that pickling can build the same composition again.
struct bandit_spec {
  std::string link = "logistic";        // logistic | probit
  std::string discount = "geometric";   // geometric | none | sliding_window
  std::string radius = "theorem1";      // theorem1 | design | constant
  std::optional<double> gamma;          // geometric only; default 0.99
  std::optional<std::size_t> window;    // sliding_window only; required there
  std::optional<double> alpha_scale;    // theorem1 (default 0.5) and design (default 1)
  std::optional<double> alpha;          // constant only; required there
  double lambda = 1.0;
  double delta = 0.7;
  double S = 1.0;
  std::optional<double> D;
  std::optional<double> c_mu;
  std::optional<std::size_t> exact_answers;
  std::optional<std::uint64_t> first_batch_seed;
  bool normalise_theta = false;
  std::optional<std::size_t> rounds;    // design only; default 1
};

/// The compiled composition that `spec` names on `pool` (bandit_logistic.cpp, bandit_probit.cpp).
std::unique_ptr<bandit_learner> make_bandit(const bandit_spec& spec, const any_pool& pool);
std::unique_ptr<bandit_learner> make_logistic_bandit(const bandit_spec& spec, const any_pool& pool);
std::unique_ptr<bandit_learner> make_probit_bandit(const bandit_spec& spec, const any_pool& pool);

/// The pieces of a learner that every model shares: forwards to `L`.
template <class L, class Base>
class learner_model : public Base {
 public:
  explicit learner_model(L l) : learner_(std::move(l)) {}
  std::vector<dpb::query> ask(Eigen::Index b) override { return learner_.ask(b); }
  void tell(std::span<const dpb::query> q, std::span<const int> l) override { learner_.tell(q, l); }
  const Eigen::VectorXd& theta_hat() const override { return learner_.theta_hat(); }
  Eigen::Index dim() const override { return learner_.dim(); }
  std::size_t round() const override { return learner_.round(); }
  std::string save() const override {
    std::ostringstream out;
    dpb::save(learner_, out);
    return std::move(out).str();
  }
  void load(const std::string& state) override {
    std::istringstream in(state);
    dpb::load(learner_, in);
  }
  const Eigen::MatrixXd& candidates() const override { return learner_.pool().candidates(); }
  std::optional<dpb::trajectory_pair> pair(Eigen::Index j) const override { return learner_.pool().pair(j); }
  const Eigen::MatrixXd* trajectories() const override {
    if constexpr (requires { learner_.pool().features(); }) return &learner_.pool().features();
    else return nullptr;
  }

 protected:
  L learner_;
};

// ---------------------------------------------------------------------------------------------
// The Python classes, one bind function per translation unit.

void bind_errors(py::module_& m);
void bind_pools(py::module_& m);
void bind_learners(py::module_& m);  // Batch, Bandit, paper_dpb
void bind_baselines(py::module_& m);
void bind_sim(py::module_& m);
void bind_env(py::module_& m);

/// A Python learner (dpb.Learner, the base of dpb.Bandit and the baselines): the compiled learner,
/// the Python pool it was built on (kept for pickling) and the class's name for messages.
struct learner_object {
  std::unique_ptr<learner> impl;
  py::object pool;
  std::string name;
  virtual ~learner_object() = default;
};

/// A batch of queries as `ask` returns it (dpb.Batch).
struct batch {
  std::vector<dpb::query> queries;
};

/// The learner inside a Python learner object (Bandit or a baseline), or dpb.InvalidArgument naming `name`.
learner& learner_of(const py::handle& object, const char* name);

/// Runs `f(learner&)` with the GIL released and the learner's lock held.
template <class F>
decltype(auto) without_gil(learner& l, F&& f) {
  py::gil_scoped_release release;
  const std::lock_guard lock(l.mutex);
  return f(l);
}

}  // namespace dpb::python
