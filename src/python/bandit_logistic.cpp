// The Bandit compositions with the logistic link.

#include "bandit_factory.hpp"

#include <dpb/core/logistic_link.hpp>

namespace dpb::python {

std::unique_ptr<bandit_learner> make_logistic_bandit(const bandit_spec& spec, const any_pool& pool) {
  return make_bandit_with<dpb::logistic_link>(spec, pool);
}

}  // namespace dpb::python
