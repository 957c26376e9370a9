#include <dpb/core/design_matrix.hpp>
#include <dpb/core/discount.hpp>
#include <dpb/core/observation_history.hpp>

#include <catch2/catch.hpp>

#include <random>
#include <vector>

namespace {

// Feeds `n` random observations through design_matrix the way the bandit does and compares V with
// the direct sum Σ_{a<t} w(a) X Xᵀ + λI over the *whole* sequence (nothing forgotten).
template <class Discount>
void check_recursion(const Discount& discount, int n, double lambda, std::mt19937_64& rng) {
  const Eigen::Index d = 3;
  std::normal_distribution<double> normal;
  dpb::design_matrix<Discount> v(d, lambda, discount);
  dpb::observation_history history(d);
  std::vector<Eigen::VectorXd> all;
  for (int t = 0; t < n; ++t) {
    Eigen::VectorXd x(d);
    for (auto& e : x) e = normal(rng);
    all.push_back(x);
    history.push(x, 1.0);
    std::optional<Eigen::VectorXd> expired;
    if (std::size_t(history.size()) > discount.horizon()) {
      expired = history.queries().col(0);
      history.pop_oldest();
    }
    v.add(x, expired ? &*expired : nullptr, history);
  }
  Eigen::MatrixXd direct = lambda * Eigen::MatrixXd::Identity(d, d);
  for (int s = 0; s < n; ++s) direct += discount.weight(std::size_t(n - 1 - s)) * all[s] * all[s].transpose();
  CAPTURE(n, (v.matrix() - direct).norm(), direct.norm());
  CHECK((v.matrix() - direct).norm() <= 1e-12 * direct.norm());
  const Eigen::MatrixXd l = v.cholesky().matrixL();
  CHECK((l * l.transpose() - direct).norm() <= 1e-12 * direct.norm());
}

// A weighting without decay(): the design matrix must sum it anew each round.
struct polynomial_discount {
  double weight(std::size_t a) const { return a < 40 ? 1.0 / (1.0 + double(a)) : 0.0; }
  std::size_t effective_memory() const { return 10; }
  double weight_sum(std::size_t t) const {
    double s = 0;
    for (std::size_t a = 0; a < t; ++a) s += weight(a);
    return s;
  }
  double tail_weight() const { return 0.0; }
  std::size_t horizon() const { return 40; }
};

}  // namespace

TEST_CASE("design matrix: recursive update equals the discounted sum", "[core][design]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  for (int n : {1, 5, 60, 400}) {
    check_recursion(dpb::geometric_discount{0.9}, n, 1.0, rng);
    check_recursion(dpb::geometric_discount{0.99}, n, 0.1, rng);
    check_recursion(dpb::no_discount{}, n, 2.0, rng);
    check_recursion(dpb::sliding_window{25}, n, 1.0, rng);
    check_recursion(polynomial_discount{}, n, 1.0, rng);
  }
}

TEST_CASE("design matrix: the lambda I term stays exact under discounting", "[core][design]") {
  // With no observation-carrying directions beyond the first axis, the other diagonal entries
  // must stay exactly λ however long γ keeps shrinking the matrix.
  dpb::design_matrix<dpb::geometric_discount> v(3, 0.7, dpb::geometric_discount{0.9});
  dpb::observation_history h(3);
  for (int t = 0; t < 1000; ++t) {
    const Eigen::Vector3d x(1.0, 0.0, 0.0);
    h.push(x, 0.0);
    v.add(x, nullptr, h);
  }
  CHECK(v.matrix()(1, 1) == Approx(0.7).epsilon(1e-15));
  CHECK(v.matrix()(2, 2) == Approx(0.7).epsilon(1e-15));
  // (0,0) = λ + Σ_{a<1000} 0.9^a = 0.7 + (1 − 0.9^1000)/0.1.
  CHECK(v.matrix()(0, 0) == Approx(0.7 + 10.0).epsilon(1e-13));
}
