// The settings' derived values and each cell's fingerprint.

#include "settings.hpp"

#include "source_hash.hpp"  // DPB_REPRODUCE_SOURCE_HASH, written by the build

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace reproduce {

std::size_t scaled_rounds(const settings& s, std::size_t r) {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(static_cast<double>(r) * s.schedule_scale)));
}

std::string_view source_hash() { return DPB_REPRODUCE_SOURCE_HASH; }

std::string profile_name(const fidelity& f) {
  const std::array points{f.random_first_batch, f.normalise_theta,      f.linear_regret,
                          f.official_abrupt,    f.published_max_regret, f.published_tosser};
  const auto set = std::count(points.begin(), points.end(), true);
  return set == 0 ? "paper" : set == std::ssize(points) ? "official" : "custom";
}

std::string fingerprint(const settings& s, const std::string& algorithm, const std::string& set_name) {
  std::ostringstream f;
  f.precision(17);  // the style of every fingerprint so far (dpb::detail::message's)
  f << "reproduce/1 code=" << source_hash() << " rounds=" << s.rounds << " batch=" << s.batch
    << " schedule=" << s.schedule_scale << " set=" << set_name;
  if (algorithm == "DPB") {
    f << " gamma=" << s.dpb.gamma << " lambda=" << s.dpb.lambda << " delta=" << s.dpb.delta << " S=" << s.dpb.S;
    if (s.pool_constants) f << " D=pool c_mu=pool";
    else f << " D=" << s.dpb.D << " c_mu=" << s.dpb.c_mu;
    f << " radius=" << s.radius
      << (s.radius == "constant" ? " alpha=" : " alpha_scale=") << (s.radius == "constant" ? s.alpha : s.dpb.alpha_scale)
      << (s.fid.random_first_batch ? " first_batch=random" : "") << (s.fid.normalise_theta ? " normalise_theta" : "");
  } else {
    f << " samples=" << s.samples << " burn_in=" << s.burn_in << " thin=" << s.thin
      << (algorithm == "MaxRegret" && s.fid.published_max_regret ? " objective=published_ratio" : "");
  }
  return f.str();
}

std::string cell_fingerprint(const settings& s, const std::string& algorithm, const std::string& set_name,
                             const std::string& scenario) {
  return fingerprint(s, algorithm, set_name) + " scenario=" + scenario +
         (scenario == "abrupt" && s.fid.official_abrupt ? "/official" : "");
}

void apply_quick(settings& s, const std::vector<std::string>& keep) {
  const auto kept = [&](std::string_view name) { return std::find(keep.begin(), keep.end(), name) != keep.end(); };
  if (!kept("seeds")) s.seeds = 3;
  s.driver_trajectories = s.tosser_trajectories = 2000;
  s.avoiding_trajectories = 400;
  s.schedule_scale = 0.2;
  if (!kept("samples")) s.samples = 50;
  if (!kept("burn_in")) s.burn_in = 200;
  if (!kept("thin")) s.thin = 10;
}

}  // namespace reproduce
