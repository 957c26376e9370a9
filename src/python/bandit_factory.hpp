#pragma once
// Builds the compiled dpb::preference_bandit that a bandit_spec names, for one link: the link is a
// template argument so that each link's compositions compile in a translation unit of their own.

#include "bindings.hpp"

#include <dpb/core/constant_radius.hpp>
#include <dpb/core/design_radius.hpp>
#include <dpb/core/geometric_discount.hpp>
#include <dpb/core/no_discount.hpp>
#include <dpb/core/preference_bandit.hpp>
#include <dpb/core/scaled.hpp>
#include <dpb/core/sliding_window.hpp>
#include <dpb/core/theorem1_radius.hpp>

namespace dpb::python {

template <class L>
class bandit_model final : public learner_model<L, bandit_learner> {
 public:
  using learner_model<L, bandit_learner>::learner_model;
  double alpha() const override { return this->learner_.alpha(); }
  const Eigen::MatrixXd& design() const override { return this->learner_.design(); }
  double c_mu() const override { return this->learner_.c_mu(); }
  double D() const override { return this->learner_.D(); }
  double multiplier() const override { return this->learner_.multiplier(); }
  std::size_t effective_memory() const override { return this->learner_.effective_memory(); }
  std::size_t exact_answers() const override { return this->learner_.exact_answers(); }
};

inline dpb::bandit_options options_of(const bandit_spec& s) {
  dpb::bandit_options o;
  o.lambda = s.lambda;
  o.delta = s.delta;
  o.S = s.S;
  o.D = s.D;
  o.c_mu = s.c_mu;
  o.exact_answers = s.exact_answers;
  o.first_batch_seed = s.first_batch_seed;
  o.normalise_theta = s.normalise_theta;
  return o;
}

template <class Link, class Discount, class Radius>
std::unique_ptr<bandit_learner> build(const bandit_spec& s, const any_pool& pool, Discount discount, Radius radius) {
  return std::visit(
      [&](const auto& p) -> std::unique_ptr<bandit_learner> {
        using pool_type = std::remove_cvref_t<decltype(*p)>;
        using bandit = dpb::preference_bandit<Link, Discount, Radius, pool_type>;
        return std::make_unique<bandit_model<bandit>>(bandit(*p, discount, radius, options_of(s), Link{}));
      },
      pool);
}

template <class Link, class Discount>
std::unique_ptr<bandit_learner> with_radius(const bandit_spec& s, const any_pool& pool, Discount discount) {
  if (s.radius == "constant") return build<Link>(s, pool, discount, dpb::constant_radius{*s.alpha});
  if (s.radius == "design")
    return build<Link>(s, pool, discount,
                       dpb::scaled<dpb::design_radius>{dpb::design_radius{s.rounds.value_or(1)}, s.alpha_scale.value_or(1.0)});
  const double scale = s.alpha_scale.value_or(0.5);
  if (scale == 1.0) return build<Link>(s, pool, discount, dpb::theorem1_radius{});
  return build<Link>(s, pool, discount, dpb::scaled<dpb::theorem1_radius>{dpb::theorem1_radius{}, scale});
}

/// The composition of `s` with link `Link`; `s` has been checked (make_bandit).
template <class Link>
std::unique_ptr<bandit_learner> make_bandit_with(const bandit_spec& s, const any_pool& pool) {
  if (s.discount == "none") return with_radius<Link>(s, pool, dpb::no_discount{});
  if (s.discount == "sliding_window") return with_radius<Link>(s, pool, dpb::sliding_window{*s.window});
  return with_radius<Link>(s, pool, dpb::geometric_discount{s.gamma.value_or(0.99)});
}

}  // namespace dpb::python
