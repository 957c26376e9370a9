// Each DPB_CASE composes preference_bandit with a type that misses one requirement of a policy
// concept, or holds a type that is no study learner in dpb::study::any_learner; compiling it must
// fail with that concept's name in the diagnostic.
#include <dpb/dpb.hpp>
#include <dpb/study/learner.hpp>

namespace {
struct no_potential {  // a link without m(x)
  double mean(double) const { return 0.5; }
  double slope(double) const { return 0.25; }
  double min_slope(double) const { return 0.25; }
};
struct no_tail {  // a discount without tail_weight()
  double weight(std::size_t) const { return 1.0; }
  std::size_t effective_memory() const { return 1; }
  double weight_sum(std::size_t t) const { return double(t); }
  std::size_t horizon() const { return 1; }
};
struct radius_of_nothing {};  // no alpha()
struct pool_without_refresh {
  Eigen::Index dim() const { return 1; }
  Eigen::Index size() const { return 1; }
  const Eigen::MatrixXd& candidates() const { return m; }
  std::optional<dpb::trajectory_pair> pair(Eigen::Index) const { return std::nullopt; }
  Eigen::MatrixXd m = Eigen::MatrixXd::Ones(1, 1);
};
struct not_a_learner {  // a user's type with none of ask, tell, theta_hat, dim, round, serialize
  int answers = 0;
};
struct unsavable_learner {  // a preference_learner without state_kind and serialize
  std::vector<dpb::query> ask(Eigen::Index) { return {}; }
  void tell(std::span<const dpb::query>, std::span<const int>) {}
  const Eigen::VectorXd& theta_hat() const { return theta; }
  Eigen::Index dim() const { return 1; }
  std::size_t round() const { return 0; }
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(1);
};
}  // namespace

#if DPB_CASE == 1
template class dpb::preference_bandit<no_potential>;
#elif DPB_CASE == 2
template class dpb::preference_bandit<dpb::logistic_link, no_tail>;
#elif DPB_CASE == 3
template class dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, radius_of_nothing>;
#elif DPB_CASE == 4
template class dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius,
                                      pool_without_refresh>;
#elif DPB_CASE == 5
dpb::scaled<radius_of_nothing> bad_scaled;
#elif DPB_CASE == 6
dpb::study::any_learner bad_learner{not_a_learner{}};
#elif DPB_CASE == 7
dpb::study::any_learner bad_learner{unsavable_learner{}};
#else
// The control: a correct composition compiles, so the failures above are about the policies.
template class dpb::preference_bandit<dpb::logistic_link, dpb::geometric_discount, dpb::theorem1_radius,
                                      dpb::fixed_pool>;
#endif
