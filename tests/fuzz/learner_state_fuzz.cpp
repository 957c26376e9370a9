// libFuzzer target: any bytes given to dpb::load of DPB, Greedy and Information either load or are
// refused with dpb::format_error / dpb::invalid_argument; a learner that loaded must then ask and
// tell without error, and a refused load must leave it as it was. Each input is tried as it is and
// re-signed (its body with a correct checksum line), so mutations reach the field parser and the
// value checks behind the checksum.

#include "../io/learners.hpp"

#include <dpb/io/learner_state.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

namespace {

using dpb_test::saved;

template <class Learner>
void try_load(Learner& learner, const std::string& bytes) {
  const std::string before = saved(learner);
  std::istringstream in(bytes);
  try {
    dpb::load(learner, in);
  } catch (const dpb::format_error&) {
    if (saved(learner) != before) std::abort();
    return;
  } catch (const dpb::invalid_argument&) {
    if (saved(learner) != before) std::abort();
    return;
  }
  const auto batch = learner.ask(3);  // a loaded learner must go on working
  learner.tell(batch, dpb_test::answers(batch));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Eigen::MatrixXd phi = dpb_test::features(1);
  static const auto bandit = dpb_test::make<dpb::discounted_bandit>(phi, 0);
  static const auto greedy = dpb_test::make<dpb::greedy_learner>(phi, 0);
  static const auto information = dpb_test::make<dpb::information_learner>(phi, 0);
  const std::string raw(reinterpret_cast<const char*>(data), size);
  const std::string body = raw.substr(0, std::min(raw.size(), raw.rfind("checksum ")));
  const std::string signed_body = dpb_test::signed_state(body);
  for (const std::string* bytes : {&raw, &signed_body}) {
    auto b = bandit;
    try_load(b, *bytes);
    auto g = greedy;
    try_load(g, *bytes);
    auto i = information;
    try_load(i, *bytes);
  }
  return 0;
}
