#include "learners.hpp"

#include <dpb/io/learner_state.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

namespace {

using dpb_test::answers;
using dpb_test::make;
using dpb_test::load_text;
using dpb_test::resigned;
using dpb_test::saved;
using dpb_test::with_field;

template <class Learner>
Learner run(std::uint64_t seed, int batches) {
  Learner learner = make<Learner>(dpb_test::features(1), seed);
  for (int t = 0; t < batches; ++t) {
    const auto batch = learner.ask(5);
    learner.tell(batch, answers(batch));
  }
  return learner;
}

}  // namespace

TEMPLATE_TEST_CASE("save/load: a loaded learner continues bit-identically", "[io][state]", dpb::discounted_bandit,
                   dpb::greedy_learner, dpb::medoid_learner, dpb::dpp_learner, dpb::information_learner,
                   dpb::max_regret_learner, dpb::random_learner) {
  TestType a = run<TestType>(11, 24);  // 120 answers: past DPB's 88 exact answers
  const std::string state = saved(a);
  TestType b = make<TestType>(dpb_test::features(1), 999);  // another seed: everything must come from the state
  load_text(b, state);
  CHECK(saved(b) == state);
  for (int t = 0; t < 5; ++t) {
    const auto qa = a.ask(5), qb = b.ask(5);
    REQUIRE(qa.size() == qb.size());
    for (std::size_t i = 0; i < qa.size(); ++i) {
      CHECK(qa[i].index == qb[i].index);
      CHECK(qa[i].score == qb[i].score);  // bitwise: every double is written exactly
      CHECK(qa[i].x == qb[i].x);
    }
    a.tell(qa, answers(qa));
    b.tell(qb, answers(qb));
    CHECK(a.theta_hat() == b.theta_hat());
  }
}

TEMPLATE_TEST_CASE("save/load: a fresh learner's state round-trips", "[io][state]", dpb::discounted_bandit,
                   dpb::greedy_learner, dpb::random_learner) {
  TestType a = make<TestType>(dpb_test::features(1), 3);
  const std::string state = saved(a);
  TestType b = make<TestType>(dpb_test::features(1), 4);
  load_text(b, state);
  CHECK(saved(b) == state);
  CHECK(a.ask(5)[0].index == b.ask(5)[0].index);
}

TEMPLATE_TEST_CASE("save/load: damaged, foreign and hostile states are refused and change nothing", "[io][state][errors]",
                   dpb::discounted_bandit, dpb::greedy_learner, dpb::information_learner) {
  const std::string state = saved(run<TestType>(11, 24));
  TestType target = run<TestType>(5, 3);
  const std::string before = saved(target);
  auto refused = [&](const std::string& text) {
    bool format = false;
    try {
      load_text(target, text);
    } catch (const dpb::format_error&) {
      format = true;
    }
    CHECK(saved(target) == before);  // the strong guarantee
    return format;
  };

  for (std::size_t n : {std::size_t(0), std::size_t(10), state.size() / 3, state.size() / 2, state.size() - 5})
    CHECK(refused(state.substr(0, n)));
  for (std::size_t at : {std::size_t(12), state.size() / 4, state.size() / 2, state.size() - 30}) {
    std::string flipped = state;
    flipped[at] ^= 0x20;
    CHECK(refused(flipped));
  }
  CHECK(refused(resigned("dpb-state 2" + state.substr(state.find(' ', 10)))));  // another version
  CHECK(refused(resigned(state.substr(0, state.rfind("checksum ")) + "extra 1\n")));  // a field after the last
  CHECK(refused(with_field(state, "round", "-1")));
  CHECK(refused(with_field(state, "round", "1")));  // fewer rounds than answers kept
  CHECK(refused(with_field(state, "theta", "4 nan 0x0p+0 0x0p+0 0x0p+0")));
  CHECK(refused(with_field(state, "theta", "4 0x1p+3 0x0p+0 0x0p+0 0x0p+0")));  // outside the ball
  CHECK(refused(with_field(state, "theta", "1000000000000 0x0p+0")));  // a length the state cannot hold
  CHECK(refused(with_field(state, "answers.labels", "1000000000 0x1p+0")));
  const auto labels = state.find("\nanswers.labels ");
  const auto first_label = state.find(' ', state.find(' ', labels + 1) + 1) + 1;
  std::string three = state;
  three.replace(first_label, state.find_first_of(" \n", first_label) - first_label, "0x1.8p+1");  // label 3
  CHECK(refused(resigned(three)));

  // A state of another kind, and one of a learner with another dimension.
  const std::string other_kind = saved(run<std::conditional_t<std::is_same_v<TestType, dpb::discounted_bandit>,
                                                              dpb::greedy_learner, dpb::discounted_bandit>>(1, 1));
  CHECK(refused(other_kind));
  TestType small = make<TestType>(Eigen::MatrixXd::Random(3, 600), 1);
  std::istringstream in(state);
  CHECK_THROWS_WITH(dpb::load(small, in), Catch::Contains("d = 4") && Catch::Contains("d = 3"));
  CHECK_THROWS_AS(load_text(small, state), dpb::invalid_argument);
}

TEST_CASE("save/load: the bandit refuses a design matrix that is not positive definite", "[io][state][errors]") {
  const std::string state = saved(run<dpb::discounted_bandit>(11, 4));
  dpb::discounted_bandit b = make<dpb::discounted_bandit>(dpb_test::features(1), 0);
  std::string v = "4 4";
  for (int i = 0; i < 16; ++i) v += i == 0 ? " -0x1p+0" : (i % 5 == 0 ? " 0x1p+0" : " 0x0p+0");
  CHECK_THROWS_AS(load_text(b, with_field(state, "design", v)), dpb::format_error);
  CHECK(b.round() == 0);
  CHECK_THROWS_AS(load_text(b, with_field(state, "multiplier", "-0x1p+0")), dpb::format_error);
  CHECK_THROWS_AS(load_text(b, with_field(state, "aged", "3")), dpb::format_error);
  CHECK_NOTHROW(load_text(b, state));
  CHECK(b.round() == 20);
}

namespace {

/// The state with each entry of its `log_density` field ("M v1 v2 …" in hexadecimal floating
/// point) replaced by `replace(j, token)`, re-signed.
template <class Replace>
std::string with_densities(const std::string& state, Replace&& replace) {
  const std::string key = "\nlog_density ";
  const auto begin = state.find(key) + key.size(), end = state.find('\n', begin);
  std::istringstream in(state.substr(begin, end - begin));
  std::size_t m = 0;
  in >> m;
  std::string value = std::to_string(m);
  for (std::size_t j = 0; j < m; ++j) {
    std::string token;
    in >> token;
    value += ' ';
    value.append(replace(j, token));
  }
  return dpb_test::with_field(state, "log_density", value);
}

/// The state with every finite density moved by `relative` of itself. A sample that its scaling
/// to unit norm left a rounding outside the ball has density −∞; that one stays.
std::string moved_densities(const std::string& state, double relative) {
  return with_densities(state, [&](std::size_t, const std::string& token) {
    const double v = std::strtod(token.c_str(), nullptr);
    if (!std::isfinite(v)) return token;
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%a", v + relative * std::abs(v));
    return std::string(buffer);
  });
}

}  // namespace

TEMPLATE_TEST_CASE("save/load: a Bayesian learner's log densities load within the rounding of another summation "
                   "order, not beyond",
                   "[io][state][errors]", dpb::greedy_learner, dpb::information_learner) {
  const TestType learner = run<TestType>(11, 24);
  const std::string state = saved(learner);
  const Eigen::ArrayXd density = learner.posterior().log_density.array();
  const Eigen::Array<bool, Eigen::Dynamic, 1> moves = density.isFinite() && density != 0.0;
  REQUIRE(moves.count() > 0);
  REQUIRE((density.isFinite() && density.abs() > 0.02).count() > 0);  // 1e-8 of it exceeds the tolerance

  // 1e-13 relative: what summing the same terms in another order can change.
  TestType near = run<TestType>(5, 3);
  load_text(near, moved_densities(state, 1e-13));
  const Eigen::ArrayXd& kept = near.posterior().log_density.array();
  for (Eigen::Index j = 0; j < density.size(); ++j) {  // kept as stored
    CAPTURE(j);
    CHECK((kept(j) != density(j)) == moves(j));
  }
  CHECK((near.posterior().w.array() == learner.posterior().w.array()).all());
  const auto a = near.ask(5), b = TestType(learner).ask(5);
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i].index == b[i].index);

  // 1e-8 relative: not a rounding difference.
  TestType far = run<TestType>(5, 3);
  const std::string before = saved(far);
  CHECK_THROWS_AS(load_text(far, moved_densities(state, 1e-8)), dpb::format_error);
  CHECK(saved(far) == before);

  // A finite density stored as −∞ or +∞ is refused, however far the tolerance would stretch.
  Eigen::Index finite = 0;
  while (!std::isfinite(density(finite))) ++finite;
  for (const char* infinity : {"-inf", "inf"}) {
    const std::string infinite_state = with_densities(state, [&](std::size_t j, const std::string& token) {
      return Eigen::Index(j) == finite ? std::string(infinity) : token;
    });
    CAPTURE(infinity);
    CHECK_THROWS_AS(load_text(far, infinite_state), dpb::format_error);
    CHECK(saved(far) == before);
  }
}
