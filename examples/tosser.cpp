// Tosser: learn how a simulated person likes a robot hand to toss a ball, on the paper's Tosser pool.
//
// The pool (paper §6, "Dataset"): 40,000 MuJoCo rollouts of the Tosser with uniformly random
// initial joint positions and controls, paired as trajectory i against i + 20,000, so K = 20,000
// queries X = Φ_A − Φ_B over the four features (horizontal range, maximum altitude, flips,
// basket). The set is generated once (in parallel, with a progress bar) and cached under the
// cache directory; later runs read it back.
//
// A simulated person with hidden unit weights θ* answers "A" with probability μ(Xᵀθ*) (eq. (3)).
// DPB (Algorithm 1) asks batches of b = 10 with the published settings. Every 50 answers the
// program prints the cosine similarity m_CS of θ̂ and θ* and the simple regret m_SR of the
// trajectory θ̂ would pick. At the end it draws the ball's flight for the trajectories that θ̂ and
// θ* pick, with the hand and the two baskets, into a PNG (through gnuplot, if it is installed).
//
//   tosser [cache_dir] [--answers N] [--seed S] [--pool-seed P] [--threads T] [--png FILE]
//
// Documented in docs/env/tosser.md.
#include <dpb/dpb.hpp>
#include <dpb/env/tosser.hpp>
#include <dpb/env/trajectory_store.hpp>

#include "example_support.hpp"
#include "gnuplot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using dpb::env::tosser;

// The built-in model's hand: the paddle's hinge sits at world z = 0.94 + lift, half-length 0.16.
constexpr double hand_z = 0.94, paddle_half_length = 0.16;
// The ball's half-length along its axis (a capsule of half-length 0.075 and radius 0.05).
constexpr double ball_half_extent = 0.125;

// Writes one trajectory as a gnuplot data block: the ball's centre in world (y, z), and every
// 40 steps its axis as a vector, so its flips show.
void write_block(std::ofstream& out, const char* title, const dpb::env::tosser_trajectory& t) {
  const auto& r = t.rollout;
  out << "# " << title << ": step world_y world_z angle axis_dy axis_dz\n";
  for (Eigen::Index k = 0; k < r.ball_y.size(); ++k) {
    const double y = tosser::ball_origin[1] + r.ball_y(k), z = tosser::ball_origin[2] + r.ball_z(k);
    const double dy = ball_half_extent * std::cos(r.ball_angle(k)), dz = ball_half_extent * std::sin(r.ball_angle(k));
    out << k << ' ' << y << ' ' << z << ' ' << r.ball_angle(k) << ' ' << dy << ' ' << dz << '\n';
  }
  out << "\n\n";
}

// Writes the data and the gnuplot script next to `png`, then runs gnuplot on it.
void draw(const fs::path& png, const dpb::env::tosser_trajectory& learned, const dpb::env::tosser_trajectory& best,
          Eigen::Index learned_index, Eigen::Index best_index) {
  fs::path data = png, script = png;
  data.replace_extension(".dat");
  script.replace_extension(".gp");
  std::ofstream out(data);
  out.precision(10);
  write_block(out, "best under theta*", best);
  write_block(out, "best under theta_hat", learned);
  out.close();

  // Equal scales on both axes; the view holds the hand, both baskets and both flights.
  double lo = -1.9, hi = 0.4, top = 1.4;
  for (const auto* t : {&best, &learned}) {
    lo = std::min(lo, t->rollout.ball_y.minCoeff() - 0.2);
    hi = std::max(hi, t->rollout.ball_y.maxCoeff() + 0.2);
    top = std::max(top, tosser::ball_origin[2] + t->rollout.ball_z.maxCoeff() + 0.2);
  }
  const int width = 1400;
  const int height = static_cast<int>(std::clamp(1250.0 * (top + 0.1) / (hi - lo) + 150.0, 360.0, 1400.0));
  std::ofstream gp(script);
  gp << "set terminal pngcairo size " << width << ',' << height << " font 'sans,11'\n"
     << "set size ratio -1\n"
     << "set output " << dpb_examples::gnuplot_quote(png.string()) << "\n"
     << "set key noenhanced outside top center horizontal\n"
     << "set title noenhanced 'Tosser: trajectory " << best_index << " is best under theta*, trajectory "
     << learned_index << (learned_index == best_index ? " (the same one)" : "") << " under the learned theta_hat"
     << " (ball axis every 40 steps; hand at the start)'\n"
     << "set xlabel 'y (m), the baskets lie toward -y'\nset ylabel 'z (m)'\n"
     << "set xrange [" << lo << ':' << hi << "]\nset yrange [-0.1:" << top << "]\n"
     << "set object 1 rect from " << lo << ",-0.1 to " << hi << ",0 fc rgb '#bdbdbd' fs solid noborder back\n";
  // The baskets: a floor and two walls each, as in the built-in model.
  int id = 2;
  for (const double c : tosser::basket_centre_y) {
    const double w = tosser::basket_half_width;
    gp << "set object " << id++ << " rect from " << c - w << ",0 to " << c + w << ',' << tosser::basket_floor_z
       << " fc rgb '#8c6d31' fs solid border lc rgb 'black' back\n";
    for (const double side : {c - w - 0.02, c + w})
      gp << "set object " << id++ << " rect from " << side << ',' << tosser::basket_floor_z << " to " << side + 0.02
         << ',' << tosser::basket_wall_z << " fc rgb '#8c6d31' fs solid border lc rgb 'black' back\n";
  }
  // The hand's paddle at the start of each trajectory.
  const char* colours[] = {"#377eb8", "#ff7f00"};
  int arrow = 1;
  for (int k = 0; k < 2; ++k) {
    const auto& t = k == 0 ? best : learned;
    const double z = hand_z + t.initial_positions(0), a = t.initial_positions(1);
    const double dy = paddle_half_length * std::cos(a), dz = paddle_half_length * std::sin(a);
    gp << "set arrow " << arrow++ << " from " << -dy << ',' << z - dz << " to " << dy << ',' << z + dz
       << " nohead lw 6 lc rgb '" << colours[k] << "' back\n";
  }
  gp << "set label 1 'near' at " << tosser::basket_centre_y[0] << ',' << tosser::basket_wall_z + 0.08
     << " center\nset label 2 'far' at " << tosser::basket_centre_y[1] << ',' << tosser::basket_wall_z + 0.08
     << " center\n";
  gp << "plot " << dpb_examples::gnuplot_quote(data.string()) << " index 0 using 2:3 with lines lw 3 lc rgb '" << colours[0]
     << "' title 'ball: best under theta*', \\\n"
     << "     '' index 0 every 40 using ($2-$5):($3-$6):(2*$5):(2*$6) with vectors nohead lw 5 lc rgb '" << colours[0]
     << "' notitle, \\\n"
     << "     '' index 1 using 2:3 with lines lw 2 dt 2 lc rgb '" << colours[1]
     << "' title 'ball: best under theta_hat', \\\n"
     << "     '' index 1 every 40 using ($2-$5):($3-$6):(2*$5):(2*$6) with vectors nohead lw 3 lc rgb '" << colours[1]
     << "' notitle\n";
  gp.close();

  if (dpb_examples::run_gnuplot(script) == 0)
    std::printf("picture: %s (data %s, script %s)\n", png.c_str(), data.c_str(), script.c_str());
  else
    std::printf("gnuplot failed or is not installed; the script is %s\n", script.c_str());
}

void print_features(const char* what, Eigen::Index index, const Eigen::Vector4d& phi) {
  std::printf("%s trajectory %td: range %.3f m, altitude %.3f m, flips %.3f, basket %.3f\n", what, index, phi(0),
              phi(1), phi(2), phi(3));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DPB on the Tosser environment with a simulated person"};
  dpb_examples::options opt{.png = "tosser.png"};
  dpb_examples::add_options(app, opt);
  CLI11_PARSE(app, argc, argv);

  // The paper's pool: 40,000 trajectories, pair i = (i, i + 20,000), cached on disk.
  const tosser env;
  dpb::pair_pool pool = dpb_examples::paper_pool(env, tosser::paper_set_size, opt);

  // DPB with the published settings asks, the simulated person answers.
  const dpb_examples::outcome result =
      dpb_examples::learn(env, std::move(pool), opt, "range, altitude, flips, basket");

  // Trajectory j of the set is simulated again from its item seed alone.
  const Eigen::Index best_index = result.best_index, learned_index = result.learned_index;
  const auto best = env.trajectory(dpb::env::item_seed(opt.pool_seed, best_index));
  const auto learned = env.trajectory(dpb::env::item_seed(opt.pool_seed, learned_index));
  print_features("best under theta*:   ", best_index, best.features);
  print_features("best under theta_hat:", learned_index, learned.features);
  draw(opt.png, learned, best, learned_index, best_index);
}
