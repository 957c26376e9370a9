#pragma once
/// \file
/// `dpb::observation_history`: the answered queries that still carry weight, newest last.

#include <dpb/core/error.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <utility>

namespace dpb {

/// The observations (X_s, R_s) a learner still needs, stored contiguously (d×n, oldest column
/// first) so eq. (5) and its derivatives are matrix–vector products. Capacity grows to at most
/// twice the discount's horizon; the live block is moved to the front when the end is reached,
/// so a push costs amortised O(d) and memory stays bounded.
class observation_history {
 public:
  explicit observation_history(Eigen::Index d = 0) : x_(d, 0), r_(0) {}

  Eigen::Index dim() const noexcept { return x_.rows(); }
  Eigen::Index size() const noexcept { return end_ - begin_; }
  bool empty() const noexcept { return size() == 0; }

  /// The live observations: X (d×n) and R (n), oldest first.
  auto queries() const { return x_.middleCols(begin_, size()); }
  auto labels() const { return r_.segment(begin_, size()); }
  /// The query of age `age` (0 = newest).
  auto query(Eigen::Index age) const { return x_.col(end_ - 1 - age); }
  double label(Eigen::Index age) const { return r_(end_ - 1 - age); }

  void push(const Eigen::Ref<const Eigen::VectorXd>& x, double r) {
    if (end_ == x_.cols()) make_room(1);
    x_.col(end_) = x;
    r_(end_) = r;
    ++end_;
  }

  /// Forgets the oldest observation.
  void pop_oldest() noexcept {
    if (begin_ < end_) ++begin_;
  }

  void clear() noexcept { begin_ = end_ = 0; }

  /// Where the live block lies in the storage.
  struct position {
    Eigen::Index begin, end;
  };
  /// Room for m more pushes that move nothing, so that `restore(where())` taken after it undoes
  /// up to m pushes and any pops (a learner's `tell` that throws rolls back this way).
  void reserve(Eigen::Index m) {
    if (end_ + m > x_.cols()) make_room(m);
  }
  position where() const noexcept { return {begin_, end_}; }
  /// Back to `p` (see `reserve`).
  void restore(position p) noexcept {
    begin_ = p.begin;
    end_ = p.end;
  }

  /// Writes X and R to, or reads them from, an archive of dpb/io/state_format.hpp (used by the
  /// learners' `serialize`). Reading refuses X of another dimension, a count mismatch or a
  /// non-finite entry with dpb::format_error; what the labels may be is the learner's to check.
  template <class Archive>
  void serialize(Archive& ar) {
    Eigen::MatrixXd x = queries();
    Eigen::VectorXd r = labels();
    ar.value("queries", x);
    ar.value("labels", r);
    if constexpr (Archive::loading) {
      constexpr const char* where = "dpb::observation_history::serialize";
      if (x.rows() != dim() && x.cols() > 0)
        detail::fail_format(where, "the queries have ", x.rows(), " rows but d = ", dim());
      if (r.size() != x.cols())
        detail::fail_format(where, r.size(), " labels for ", x.cols(), " queries");
      if (!x.allFinite() || !r.allFinite()) detail::fail_format(where, "a non-finite query or label");
      observation_history loaded(dim());
      for (Eigen::Index s = 0; s < x.cols(); ++s) loaded.push(x.col(s), r(s));
      *this = std::move(loaded);
    }
  }

 private:
  /// Room for m more pushes at the end.
  void make_room(Eigen::Index m) {
    const Eigen::Index n = size();
    if (begin_ > 0 && n + m <= x_.cols() / 2) {  // enough free space in front: compact
      for (Eigen::Index j = 0; j < n; ++j) {
        x_.col(j) = x_.col(begin_ + j);
        r_(j) = r_(begin_ + j);
      }
    } else {  // grow
      const Eigen::Index cap = std::max<Eigen::Index>({16, 2 * x_.cols(), n + m});
      Eigen::MatrixXd x(x_.rows(), cap);
      Eigen::VectorXd r(cap);
      x.leftCols(n) = x_.middleCols(begin_, n);
      r.head(n) = r_.segment(begin_, n);
      x_.swap(x);
      r_.swap(r);
    }
    begin_ = 0;
    end_ = n;
  }

  Eigen::MatrixXd x_;
  Eigen::VectorXd r_;
  Eigen::Index begin_ = 0;
  Eigen::Index end_ = 0;
};

}  // namespace dpb
