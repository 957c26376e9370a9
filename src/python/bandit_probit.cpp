// The Bandit compositions with the probit link.

#include "bandit_factory.hpp"

#include <dpb/core/probit_link.hpp>

namespace dpb::python {

std::unique_ptr<bandit_learner> make_probit_bandit(const bandit_spec& spec, const any_pool& pool) {
  return make_bandit_with<dpb::probit_link>(spec, pool);
}

}  // namespace dpb::python
