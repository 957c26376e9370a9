// Driver: learn how a simulated person likes a car to drive, on the paper's Driver pool.
//
// The pool (paper §6, "Dataset"): 40,000 Driver trajectories with uniformly random controls,
// paired as trajectory i against i + 20,000, so K = 20,000 queries X = Φ_A − Φ_B over the four
// features (lane, speed, heading, other car). The set is generated once (in parallel, with a
// progress bar) and cached under the cache directory; later runs read it back.
//
// A simulated person with hidden unit weights θ* answers "A" with probability μ(Xᵀθ*) (eq. (3)).
// DPB (Algorithm 1) asks batches of b = 10 with the published settings. Every 50 answers the
// program prints the cosine similarity m_CS of θ̂ and θ* and the simple regret m_SR of the
// trajectory θ̂ would pick. At the end it draws the road, both cars, and the trajectories that
// θ̂ and θ* pick into a PNG (through gnuplot, if it is installed).
//
//   driver [cache_dir] [--answers N] [--seed S] [--pool-seed P] [--threads T] [--png FILE]
//
// Documented in docs/env/driver.md.
#include <dpb/dpb.hpp>
#include <dpb/env/driver.hpp>
#include <dpb/env/trajectory_store.hpp>

#include "example_support.hpp"
#include "gnuplot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace {

namespace fs = std::filesystem;
using dpb::env::driver;

// Car outline (length along its heading × width), in road units; a lane is 0.17 wide.
constexpr double car_length = 0.09, car_width = 0.05;

// The corners of a car at state s, as (along the road, across the road) = (y, x) points.
std::array<std::array<double, 2>, 4> car_corners(const Eigen::Vector4d& s) {
  const double c = std::cos(s(2)), n = std::sin(s(2));
  std::array<std::array<double, 2>, 4> corners{};
  const double along[4] = {car_length / 2, car_length / 2, -car_length / 2, -car_length / 2};
  const double side[4] = {car_width / 2, -car_width / 2, -car_width / 2, car_width / 2};
  for (int k = 0; k < 4; ++k) {
    const double x = s(0) + along[k] * c - side[k] * n;
    const double y = s(1) + along[k] * n + side[k] * c;
    corners[static_cast<std::size_t>(k)] = {y, x};
  }
  return corners;
}

void car_object(std::ofstream& gp, int id, const Eigen::Vector4d& s, const char* colour, double opacity) {
  const auto corners = car_corners(s);
  gp << "set object " << id << " polygon from " << corners[0][0] << ',' << corners[0][1];
  for (int k = 1; k < 4; ++k) gp << " to " << corners[static_cast<std::size_t>(k)][0] << ',' << corners[static_cast<std::size_t>(k)][1];
  gp << " to " << corners[0][0] << ',' << corners[0][1] << " fc rgb '" << colour << "' fs transparent solid "
     << opacity << " border lc rgb 'black' front\n";
}

// Writes the data and the gnuplot script next to `png`, then runs gnuplot on it.
void draw(const fs::path& png, const dpb::env::driver_trajectory& learned, const dpb::env::driver_trajectory& best,
          Eigen::Index learned_index, Eigen::Index best_index) {
  fs::path data = png, script = png;
  data.replace_extension(".dat");
  script.replace_extension(".gp");
  std::ofstream out(data);
  out.precision(10);
  auto block = [&](const char* title, const dpb::env::driver_states& states, const Eigen::Vector4d& start) {
    out << "# " << title << ": step y x theta v\n0 " << start(1) << ' ' << start(0) << ' ' << start(2) << ' '
        << start(3) << '\n';
    for (Eigen::Index k = 0; k < states.cols(); ++k)
      out << k + 1 << ' ' << states(1, k) << ' ' << states(0, k) << ' ' << states(2, k) << ' ' << states(3, k)
          << '\n';
    out << "\n\n";
  };
  block("other car", best.rollout.other, driver::other_start());
  block("robot, best under theta*", best.rollout.robot, driver::robot_start());
  block("robot, best under theta_hat", learned.rollout.robot, driver::robot_start());
  out.close();

  // Equal scales on both axes, so the cars and the road keep their true shape.
  double lo = -0.5, hi = 0.5, left = -0.34, right = 0.34;
  for (const auto* s : {&best.rollout.other, &best.rollout.robot, &learned.rollout.robot}) {
    lo = std::min(lo, s->row(1).minCoeff() - 0.1);
    hi = std::max(hi, s->row(1).maxCoeff() + 0.1);
    left = std::min(left, s->row(0).minCoeff() - 0.08);
    right = std::max(right, s->row(0).maxCoeff() + 0.08);
  }
  const int width = 1400;
  const int height = static_cast<int>(std::clamp(1250.0 * (right - left) / (hi - lo) + 150.0, 320.0, 1400.0));
  std::ofstream gp(script);
  gp << "set terminal pngcairo size " << width << ',' << height << " font 'sans,11'\n"
     << "set size ratio -1\n"
     << "set output " << dpb_examples::gnuplot_quote(png.string()) << "\n"
     << "set key noenhanced outside top center horizontal\n"
     << "set title noenhanced 'Driver: trajectory " << best_index << " is best under theta*, trajectory "
     << learned_index << (learned_index == best_index ? " (the same one)" : "") << " under the learned theta_hat"
     << " (points every 10 steps; cars at the last step, faint at the start)'\n"
     << "set xlabel 'along the road (y)'\nset ylabel 'across the road (x)'\n"
     << "set xrange [" << lo << ':' << hi << "]\nset yrange [" << left << ':' << right << "]\n"
     // The road: three lanes centred at x = -0.17, 0, 0.17, each 0.17 wide.
     << "set object 1 rect from " << lo << ",-0.255 to " << hi << ",0.255 fc rgb '#d9d9d9' fs solid noborder back\n"
     << "set arrow 1 from " << lo << ",0.255 to " << hi << ",0.255 nohead lc rgb '#404040' lw 3 back\n"
     << "set arrow 2 from " << lo << ",-0.255 to " << hi << ",-0.255 nohead lc rgb '#404040' lw 3 back\n"
     << "set arrow 3 from " << lo << ",0.085 to " << hi << ",0.085 nohead lc rgb 'white' lw 2 dt 2 back\n"
     << "set arrow 4 from " << lo << ",-0.085 to " << hi << ",-0.085 nohead lc rgb 'white' lw 2 dt 2 back\n";
  car_object(gp, 10, best.rollout.other.col(driver::steps - 1), "#e41a1c", 0.9);
  car_object(gp, 11, best.rollout.robot.col(driver::steps - 1), "#377eb8", 0.9);
  car_object(gp, 12, learned.rollout.robot.col(driver::steps - 1), "#ff7f00", 0.9);
  car_object(gp, 13, driver::other_start(), "#e41a1c", 0.25);
  car_object(gp, 14, driver::robot_start(), "#377eb8", 0.25);
  gp << "plot " << dpb_examples::gnuplot_quote(data.string()) << " index 0 using 2:3 with linespoints pi 10 pt 7 lw 2 lc rgb '#e41a1c' title 'other car', \\\n"
     << "     '' index 1 using 2:3 with linespoints pi 10 pt 7 lw 4 lc rgb '#377eb8' title 'robot: best under theta*', \\\n"
     << "     '' index 2 using 2:3 with linespoints pi 10 pt 6 lw 2 dt 2 lc rgb '#ff7f00' title 'robot: best under theta_hat'\n";
  gp.close();

  if (dpb_examples::run_gnuplot(script) == 0)
    std::printf("picture: %s (data %s, script %s)\n", png.c_str(), data.c_str(), script.c_str());
  else
    std::printf("gnuplot failed or is not installed; the script is %s\n", script.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DPB on the Driver environment with a simulated person"};
  dpb_examples::options opt{.png = "driver.png"};
  dpb_examples::add_options(app, opt);
  CLI11_PARSE(app, argc, argv);

  // The paper's pool: 40,000 trajectories, pair i = (i, i + 20,000), cached on disk.
  const driver env;
  dpb::pair_pool pool = dpb_examples::paper_pool(env, driver::paper_set_size, opt);

  // DPB with the published settings asks, the simulated person answers.
  const dpb_examples::outcome result =
      dpb_examples::learn(env, std::move(pool), opt, "lane, speed, heading, other car");

  // Trajectory j of the set is regenerated from its item seed alone.
  const Eigen::Index best_index = result.best_index, learned_index = result.learned_index;
  const auto best = env.trajectory(dpb::env::item_seed(opt.pool_seed, best_index));
  const auto learned = env.trajectory(dpb::env::item_seed(opt.pool_seed, learned_index));
  std::printf("best under theta*:    trajectory %td, features [%.3f, %.3f, %.3f, %.3f]\n", best_index,
              best.features(0), best.features(1), best.features(2), best.features(3));
  std::printf("best under theta_hat: trajectory %td, features [%.3f, %.3f, %.3f, %.3f]\n", learned_index,
              learned.features(0), learned.features(1), learned.features(2), learned.features(3));
  draw(opt.png, learned, best, learned_index, best_index);
}
