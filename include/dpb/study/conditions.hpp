#pragma once
/// \file
/// The conditions of the paper's studies (§8.1.5): DPB and Greedy with the published settings.

#include <dpb/baselines/adaptive_metropolis.hpp>
#include <dpb/baselines/bayesian_learner.hpp>
#include <dpb/baselines/mcmc_schedule.hpp>
#include <dpb/baselines/paper_baselines.hpp>
#include <dpb/baselines/paper_dpb.hpp>
#include <dpb/study/learner.hpp>

#include <string>
#include <utility>
#include <vector>

namespace dpb::study {

/// DPB as published (`dpb::make_paper_dpb` with `settings`); deterministic, so the seed is unused.
inline condition dpb_condition(std::string name = "DPB", paper_dpb_settings settings = {}) {
  return {std::move(name), [settings](const pair_pool& pool, std::uint64_t) {
            return any_learner(make_paper_dpb(pool, settings));
          }};
}

/// Greedy (batch active learning by volume removal, `dpb::greedy_learner`) with the published
/// sampler schedule by default.
inline condition greedy_condition(std::string name = "Greedy", mcmc_schedule schedule = {}) {
  return {std::move(name), [schedule](const pair_pool& pool, std::uint64_t seed) {
            return any_learner(greedy_learner(pool, seed, {}, {}, adaptive_metropolis{schedule}));
          }};
}

/// The paper's two conditions, DPB then Greedy.
inline std::vector<condition> paper_conditions() { return {dpb_condition(), greedy_condition()}; }

}  // namespace dpb::study
