#pragma once
/// \file
/// `dpb::study::any_learner`: one condition's learner behind a value type, so a study can hold
/// conditions of different types chosen at run time (a study file names them), and
/// `dpb::study::condition`: a named way to build one.

#include <dpb/core/concepts.hpp>
#include <dpb/core/pair_pool.hpp>
#include <dpb/core/query.hpp>
#include <dpb/io/learner_state.hpp>

#include <Eigen/Core>

#include <concepts>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace dpb::study {

/// A learner a study can run: a `preference_learner` whose state the library can save and load
/// (`dpb::savable_learner`), since a study stores it after every answered batch.
/// Models: dpb::paper_dpb, every dpb::bayesian_learner, any preference_bandit.
template <class L>
concept study_learner = preference_learner<L> && savable_learner<L>;

/// Any `study_learner`, held by value (copying copies the learner). ask, tell, theta_hat, dim
/// and round forward to it; `save` and `load` use the library's state format
/// (io/learner_state.hpp) and `load` keeps the strong guarantee of dpb::load.
class any_learner {
 public:
  template <study_learner L>
    requires(!std::same_as<std::remove_cvref_t<L>, any_learner>)
  any_learner(L learner) : self_(std::make_unique<model<L>>(std::move(learner))) {}  // NOLINT: implicit on purpose

  any_learner(const any_learner& other) : self_(other.self_->clone()) {}
  any_learner(any_learner&&) noexcept = default;
  any_learner& operator=(const any_learner& other) {
    if (this != &other) self_ = other.self_->clone();
    return *this;
  }
  any_learner& operator=(any_learner&&) noexcept = default;
  ~any_learner() = default;

  std::vector<query> ask(Eigen::Index b) { return self_->ask(b); }
  void tell(std::span<const query> queries, std::span<const int> labels) { self_->tell(queries, labels); }
  const Eigen::VectorXd& theta_hat() const { return self_->theta_hat(); }
  Eigen::Index dim() const { return self_->dim(); }
  std::size_t round() const { return self_->round(); }

  /// The learner's state in the library's save format.
  std::string save() const { return self_->save(); }
  /// Restores a state written by `save` of a learner of the same type and pool; throws
  /// dpb::format_error and leaves the learner as it was for anything else.
  void load(const std::string& state) { self_->load(state); }

 private:
  struct interface {
    virtual ~interface() = default;
    virtual std::unique_ptr<interface> clone() const = 0;
    virtual std::vector<query> ask(Eigen::Index b) = 0;
    virtual void tell(std::span<const query> queries, std::span<const int> labels) = 0;
    virtual const Eigen::VectorXd& theta_hat() const = 0;
    virtual Eigen::Index dim() const = 0;
    virtual std::size_t round() const = 0;
    virtual std::string save() const = 0;
    virtual void load(const std::string& state) = 0;
  };

  template <class L>
  struct model final : interface {
    explicit model(L l) : learner(std::move(l)) {}
    std::unique_ptr<interface> clone() const override { return std::make_unique<model>(learner); }
    std::vector<query> ask(Eigen::Index b) override { return learner.ask(b); }
    void tell(std::span<const query> queries, std::span<const int> labels) override { learner.tell(queries, labels); }
    const Eigen::VectorXd& theta_hat() const override { return learner.theta_hat(); }
    Eigen::Index dim() const override { return learner.dim(); }
    std::size_t round() const override { return learner.round(); }
    std::string save() const override {
      std::ostringstream out;
      dpb::save(learner, out);
      return std::move(out).str();
    }
    void load(const std::string& state) override {
      std::istringstream in(state);
      dpb::load(learner, in);
    }
    L learner;
  };

  std::unique_ptr<interface> self_;
};

/// One condition of a study (an independent variable's level): its name, as reports show it, and
/// how to build its learner on the study's pool for one participant's seed. The same pool and seed
/// must give the same learner (the session's replay relies on it).
///
///     dpb::study::condition mine{"Mine", [](const dpb::pair_pool& pool, std::uint64_t seed) {
///       return dpb::study::any_learner(my_learner(pool, seed));
///     }};
struct condition {
  std::string name;
  std::function<any_learner(const pair_pool& pool, std::uint64_t seed)> make;
};

}  // namespace dpb::study
