// For every learner: thousands of random calls, valid and invalid. After each refused call the
// saved state must be what it was; after each accepted one the learner must still ask and tell.

#include "learners.hpp"

#include <dpb/io/learner_state.hpp>

#include <catch2/catch.hpp>

#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using dpb_test::saved;

struct tally {
  int accepted = 0, refused = 0;
};

/// One random call on `learner` (`last`: the batch it asked last, not empty): true if it was accepted.
template <class Learner>
bool random_call(Learner& learner, std::vector<dpb::query>& last, const std::string& good_state, std::mt19937_64& rng,
                 std::string& what) {
  const Eigen::Index k = learner.pool().size();
  std::uniform_int_distribution<int> kind(0, 9);
  try {
    const int call = kind(rng);
    what = "call " + std::to_string(call);
    switch (call) {
      case 0: {  // ask with any b
        const Eigen::Index b = std::uniform_int_distribution<Eigen::Index>(-2, k + 2)(rng);
        last = learner.ask(b);
        return true;
      }
      case 1: case 2: case 3: {  // tell the last batch, labels sometimes bad
        std::vector<int> labels = dpb_test::answers(last);
        if (rng() % 4 == 0) labels[rng() % labels.size()] = int(rng() % 5) - 2;
        if (rng() % 8 == 0) labels.pop_back();
        learner.tell(last, labels);
        last.clear();
        return true;
      }
      case 4: {  // a query vector damaged in one entry
        std::vector<dpb::query> bad = last;
        const double values[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                 1e150, -3e9, 0.0};
        bad[rng() % bad.size()].x(Eigen::Index(rng() % 4)) = values[rng() % 5];
        if (rng() % 5 == 0) bad[0].x.resize(3);
        learner.tell(bad, dpb_test::answers(last));
        last.clear();
        return true;
      }
      case 5: {  // an empty batch
        learner.tell(std::vector<dpb::query>{}, std::vector<int>{});
        return true;
      }
      case 6: case 7: {  // a damaged saved state: truncated or one byte changed
        std::string s = good_state;
        if (rng() % 2 == 0) s.resize(rng() % s.size());
        else s[rng() % s.size()] ^= char(1 + rng() % 255);
        std::istringstream in(s);
        dpb::load(learner, in);
        return true;
      }
      default: {  // a good state: accepted
        std::istringstream in(good_state);
        dpb::load(learner, in);
        last.clear();
        return true;
      }
    }
  } catch (const std::invalid_argument& e) {
    what += std::string(": ") + e.what();
  } catch (const dpb::format_error& e) {
    what += std::string(": ") + e.what();
  }
  return false;
}

template <class Learner>
tally hammer(int calls, std::uint64_t seed) {
  Learner learner = dpb_test::make<Learner>(dpb_test::features(2), seed);
  std::vector<dpb::query> first = learner.ask(4);
  learner.tell(first, dpb_test::answers(first));
  const std::string good_state = saved(learner);
  std::mt19937_64 rng{seed};
  std::vector<dpb::query> last;
  tally out;
  for (int i = 0; i < calls; ++i) {
    if (last.empty()) last = learner.ask(3);  // the batch the calls below tell, well or badly
    const std::string before = saved(learner);
    std::string what;
    if (random_call(learner, last, good_state, rng, what)) {
      ++out.accepted;
      if (i % 25 == 0) {  // still usable: a fresh batch asked and told
        auto probe = learner;
        const auto batch = probe.ask(3);
        probe.tell(batch, dpb_test::answers(batch));
      }
    } else {
      ++out.refused;
      INFO("refused " << what);
      REQUIRE(saved(learner) == before);
    }
  }
  return out;
}

}  // namespace

TEMPLATE_TEST_CASE("strong guarantee: random valid and invalid calls never change a learner they are refused by",
                   "[io][errors][reliability]", dpb::discounted_bandit, dpb::greedy_learner, dpb::medoid_learner,
                   dpb::dpp_learner, dpb::information_learner, dpb::max_regret_learner, dpb::random_learner) {
  // Medoid and DPP cluster the top 600 candidates in every ask, so they get fewer calls.
  constexpr bool clustering = std::is_same_v<TestType, dpb::medoid_learner> || std::is_same_v<TestType, dpb::dpp_learner>;
  const tally t = hammer<TestType>(std::is_same_v<TestType, dpb::discounted_bandit> ? 3000 : clustering ? 1000 : 1500,
                                   Catch::rngSeed() + 17);
  INFO("accepted " << t.accepted << ", refused " << t.refused);
  CHECK(t.accepted > 300);
  CHECK(t.refused > 300);
}
