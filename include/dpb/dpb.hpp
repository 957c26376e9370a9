#pragma once
/// \file
/// The dpb core: everything needed to run the discounted preference bandit. Needs only Eigen
/// and Boost.Math; the environments, baselines and simulation live in their own headers.

#include <dpb/core/concepts.hpp>
#include <dpb/core/design_matrix.hpp>
#include <dpb/core/discount.hpp>
#include <dpb/core/discounted_mle.hpp>
#include <dpb/core/error.hpp>
#include <dpb/core/link.hpp>
#include <dpb/core/observation_history.hpp>
#include <dpb/core/pool.hpp>
#include <dpb/core/preference_bandit.hpp>
#include <dpb/core/query.hpp>
#include <dpb/core/radius.hpp>
#include <dpb/io/learner_state.hpp>
