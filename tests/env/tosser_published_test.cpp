// Tests of the published-parameter Tosser model (tosser::published, tosser::published_model) and
// of loading a model file under other joint and actuator names (tosser_names).

#include <dpb/env/tosser.hpp>
#include <dpb/env/trajectory_store.hpp>

#include "tosser_support.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace {

using dpb::env::tosser;
using dpb::env::tosser_names;

using dpb_test::vec;

using dpb_test::message_of;

/// `text` with every occurrence of each `from` replaced by its `to`.
std::string renamed(std::string text, const std::vector<std::pair<std::string, std::string>>& renames) {
  for (const auto& [from, to] : renames) {
    std::size_t at = 0, count = 0;
    while ((at = text.find(from, at)) != std::string::npos) {
      text.replace(at, from.size(), to);
      at += to.size();
      ++count;
    }
    REQUIRE(count > 0);
  }
  return text;
}

/// published_model() under the joint and actuator names of the published code's file: the same
/// physics, written with that file's names (`tosser_names::published_code()`).
std::string published_model_with_published_names() {
  return renamed(std::string(tosser::published_model()), {{"\"hand_lift\"", "\"wr_js\""},
                                                          {"\"hand_tilt\"", "\"wr_jr\""},
                                                          {"\"ball_z\"", "\"ballz\""},
                                                          {"\"ball_y\"", "\"bally\""},
                                                          {"\"ball_spin\"", "\"ballx\""},
                                                          {"name=\"lift\"", "name=\"a1\""},
                                                          {"name=\"tilt\"", "name=\"a2\""}});
}

/// A scratch directory, removed at the end of the scope.
class scratch_dir {
 public:
  explicit scratch_dir(const std::string& name) : path_(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~scratch_dir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  scratch_dir(const scratch_dir&) = delete;
  scratch_dir& operator=(const scratch_dir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

std::filesystem::path write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  REQUIRE(out.good());
  return file;
}

/// Volume of a capsule of radius r and half-length h: a cylinder and a sphere.
double capsule_volume(double r, double h) { return std::numbers::pi * r * r * (2.0 * h + 4.0 / 3.0 * r); }

}  // namespace

TEST_CASE("tosser published: the model loads and encodes the published parameters", "[env][tosser][published]") {
  const tosser env = tosser::published();
  const mjModel& m = env.model();
  CHECK(m.nq == 5);
  CHECK(m.nv == 5);
  CHECK(m.nu == 2);

  // Simulation and solver: timestep 0.002 s, Euler, PGS with 50 iterations, gravity 9.81.
  CHECK(m.opt.timestep == 0.002);
  CHECK(m.opt.integrator == mjINT_EULER);
  CHECK(m.opt.solver == mjSOL_PGS);
  CHECK(m.opt.iterations == 50);
  CHECK(m.opt.cone == mjCONE_PYRAMIDAL);
  CHECK(m.opt.gravity[2] == -9.81);

  // Joints: the hand's slide (damping 10) and hinge (damping 1) limited to the published ranges,
  // anchored at the pivot (0, 0, 0.7); the ball's three joints unlimited, damping 0.01; no
  // rotor inertia anywhere.
  auto joint = [&](const char* name) {
    const int id = mj_name2id(&m, mjOBJ_JOINT, name);
    REQUIRE(id >= 0);
    return id;
  };
  const int lift = joint("hand_lift"), tilt = joint("hand_tilt");
  const int bz = joint("ball_z"), by = joint("ball_y"), spin = joint("ball_spin");
  CHECK(m.jnt_type[lift] == mjJNT_SLIDE);
  CHECK(m.jnt_type[tilt] == mjJNT_HINGE);
  CHECK(m.jnt_type[bz] == mjJNT_SLIDE);
  CHECK(m.jnt_type[by] == mjJNT_SLIDE);
  CHECK(m.jnt_type[spin] == mjJNT_HINGE);
  CHECK(m.jnt_limited[lift] == 1);
  CHECK(m.jnt_range[2 * lift] == -0.6);
  CHECK(m.jnt_range[2 * lift + 1] == 0.25);
  CHECK(m.jnt_limited[tilt] == 1);
  CHECK(m.jnt_range[2 * tilt] == -1.57);
  CHECK(m.jnt_range[2 * tilt + 1] == 0.8);
  CHECK(m.dof_damping[m.jnt_dofadr[lift]] == 10.0);
  CHECK(m.dof_damping[m.jnt_dofadr[tilt]] == 1.0);
  for (const int j : {bz, by, spin}) {
    CHECK(m.jnt_limited[j] == 0);
    CHECK(m.dof_damping[m.jnt_dofadr[j]] == 0.01);
  }
  for (int v = 0; v < m.nv; ++v) CHECK(m.dof_armature[v] == 0.0);
  for (const int j : {lift, bz})
    CHECK((m.jnt_axis[3 * j] == 0 && m.jnt_axis[3 * j + 1] == 0 && m.jnt_axis[3 * j + 2] == 1));
  CHECK((m.jnt_axis[3 * by] == 0 && m.jnt_axis[3 * by + 1] == 1 && m.jnt_axis[3 * by + 2] == 0));
  for (const int j : {tilt, spin})
    CHECK((m.jnt_axis[3 * j] == 1 && m.jnt_axis[3 * j + 1] == 0 && m.jnt_axis[3 * j + 2] == 0));
  const dpb::env::mj_data_ptr data(mj_makeData(&m));
  mj_forward(&m, data.get());
  CHECK(data->xanchor[3 * tilt + 1] == 0.0);
  CHECK(data->xanchor[3 * tilt + 2] == Approx(0.7).margin(1e-15));

  // Motors: gear 35, ctrlrange ±1, each on its joint.
  for (const auto& [name, driven] : {std::pair{"lift", lift}, std::pair{"tilt", tilt}}) {
    const int a = mj_name2id(&m, mjOBJ_ACTUATOR, name);
    REQUIRE(a >= 0);
    CHECK(m.actuator_gear[6 * a] == 35.0);
    CHECK(m.actuator_ctrllimited[a] == 1);
    CHECK(m.actuator_ctrlrange[2 * a] == -1.0);
    CHECK(m.actuator_ctrlrange[2 * a + 1] == 1.0);
    CHECK(m.actuator_trnid[2 * a] == driven);
  }

  // Contacts: every geom collides with every other, friction 1, margin 1 mm, solref (0.02, 1),
  // solimp (0.8, 0.8, 0.01); condim 3, and 1 on the baskets.
  for (int g = 0; g < m.ngeom; ++g) {
    const std::string name = mj_id2name(&m, mjOBJ_GEOM, g);
    INFO("geom " << name);
    CHECK(m.geom_contype[g] == 1);
    CHECK(m.geom_conaffinity[g] == 1);
    CHECK(m.geom_friction[3 * g] == 1.0);
    CHECK(m.geom_margin[g] == 0.001);
    CHECK(m.geom_solref[mjNREF * g] == 0.02);
    CHECK(m.geom_solref[mjNREF * g + 1] == 1.0);
    CHECK(m.geom_solimp[mjNIMP * g] == 0.8);
    CHECK(m.geom_solimp[mjNIMP * g + 1] == 0.8);
    CHECK(m.geom_solimp[mjNIMP * g + 2] == 0.01);
    const bool basket = name.find("basket") != std::string::npos || name.find("_wall_") != std::string::npos ||
                        name.find("_floor") != std::string::npos;
    CHECK(m.geom_condim[g] == (basket ? 1 : 3));
  }

  // Masses from the geoms at 1000 kg/m³: the ball one capsule (r 0.05, half-length 0.075), the
  // hand two capsules of radius 0.02 and lengths √(0.1² + 0.1²) and 0.05.
  const int ball = mj_name2id(&m, mjOBJ_GEOM, "ball");
  REQUIRE(ball >= 0);
  CHECK(m.geom_type[ball] == mjGEOM_CAPSULE);
  CHECK(m.geom_size[3 * ball] == 0.05);
  CHECK(m.geom_size[3 * ball + 1] == 0.075);
  const int ball_body = m.geom_bodyid[ball];
  CHECK(m.body_mass[ball_body] == Approx(1000.0 * capsule_volume(0.05, 0.075)).epsilon(1e-12));
  const int hand_body = mj_name2id(&m, mjOBJ_BODY, "hand");
  REQUIRE(hand_body >= 0);
  const double hand_mass = 1000.0 * (capsule_volume(0.02, std::sqrt(0.02) / 2.0) + capsule_volume(0.02, 0.025));
  CHECK(m.body_mass[hand_body] == Approx(hand_mass).epsilon(1e-12));

  // The ball stands along z with its centre at published_ball_origin.
  for (int k = 0; k < 3; ++k) CHECK(data->geom_xpos[3 * ball + k] == tosser::published_ball_origin[static_cast<std::size_t>(k)]);
  CHECK(data->geom_xmat[9 * ball + 8] == 1.0);  // the capsule's axis (its z) is world z

  // A different model, so a different cache key; the built-in default keeps its own.
  CHECK(env.parameters() != tosser().parameters());
  CHECK(env.names() == tosser_names{});
  CHECK(env.dim() == 4);
}

TEST_CASE("tosser published: a zero-control rollout gives the features of a free fall to the ground",
          "[env][tosser][published]") {
  // The hand starts tilted by 0.785 rad, hanging below its pivot out of the ball's way, and the
  // ball upright at ball_y = −0.1 (world y = −0.18), its lowest point 0.875 m above the ground.
  // With no control:
  // - the hand turns until its ledge rests on the post (below), never within reach of the ball;
  // - the ball falls freely until it lands, about 0.42 s in (step ≈ 211), standing on its
  //   rounded end. No force ever has a y component or a moment about x, so y and the angle
  //   stay put; the upright capsule is an unstable equilibrium, but a rounding-sized tilt grows
  //   as e^{λt} with λ = √(m g ℓ / I_c) ≈ 6 /s (ℓ = 0.075 m from the end's centre to the centre
  //   of mass, I_c its inertia about the contact point), so it stays below 1e-3 rad — and its
  //   drift below 1e-4 m — in the 1.6 s left.
  const tosser env = tosser::published();
  const Eigen::VectorXd initial = vec({0.0, 0.785, 0.0, -0.1, 0.0});
  const auto r = env.rollout(initial, Eigen::VectorXd::Zero(4));
  const Eigen::Vector4d phi = tosser::features(r);
  INFO("features " << phi.transpose() << "; ball ends at (y, z, angle) = (" << r.ball_y(999) << ", "
                   << r.ball_z(999) << ", " << r.ball_angle(999) << "), hand at (" << r.hand_lift(999) << ", "
                   << r.hand_tilt(999) << ")");

  // Free fall of the ball's z slide under MuJoCo's Euler step, which takes joint damping
  // implicitly: (m + h b) v' = m v − h m g, then z' = z + h v'. The ball is a capsule of
  // 1000 kg/m³, b = 0.01, h = 0.002. Entry 200 is the state after 201 steps.
  const double mass = 1000.0 * capsule_volume(0.05, 0.075), b = 0.01, h = 0.002, g = 9.81;
  double v = 0.0, z = 0.0;
  for (int step = 0; step < 201; ++step) {
    v = (mass * v - h * mass * g) / (mass + h * b);
    z += h * v;
  }
  // Still falling at entry 200 (its bottom at 0.875 + z > 0), so that is the highest recorded
  // point: Φ₁ = z(200).
  REQUIRE(0.875 + z > 0.0);
  CHECK(r.ball_z(200) == Approx(z).margin(1e-12));
  CHECK(phi(1) == Approx(z).margin(1e-12));

  // Φ₀ = −min y = 0.1, Φ₂ = 0 up to the toppling's growth.
  CHECK(phi(0) == Approx(0.1).margin(1e-4));
  CHECK(phi(2) >= 0.0);
  CHECK(phi(2) <= 1e-4);

  // At rest on the ground: the contact takes effect 1 mm before touching (margin) and holds the
  // ball by a soft penetration into that millimetre, so the centre lies between 0.125 (touching)
  // and 0.126 above the ground: ball_z ∈ (−0.875, −0.874).
  const double y_end = r.ball_y(999), z_end = r.ball_z(999);
  CHECK(std::abs(y_end + 0.1) <= 1e-4);
  CHECK(z_end > -0.875);
  CHECK(z_end < -0.874);
  CHECK(std::abs(r.ball_z(999) - r.ball_z(900)) < 1e-9);  // at rest
  // Φ₃: the nearer target is (−0.9, −0.85), at (0.8, z_end + 0.85) from the ball, so
  // Φ₃ = exp(−3 hypot(0.8, z_end + 0.85)) with |z_end + 0.85| ∈ (0.024, 0.025), and y within 1e-4.
  CHECK(phi(3) >= std::exp(-3.0 * std::hypot(0.8 + 1e-4, 0.025)));
  CHECK(phi(3) <= std::exp(-3.0 * std::hypot(0.8 - 1e-4, 0.024)));

  // The hand: gravity turns it toward +tilt, and it comes to rest with its ledge against the
  // post. The ledge starts at R(θ)·(−0.1, −0.1) from the pivot, at distance 0.1 (cos θ − sin θ)
  // from the post's axis; both capsules have radius 0.02, so the contact acts from
  // 0.1 (cos θ − sin θ) = 0.041 (margin) to 0.04 (touching): θ ∈ (acos(0.41/√2), acos(0.4/√2)) − π/4.
  const double theta_margin = std::acos(0.41 / std::numbers::sqrt2) - std::numbers::pi / 4.0;
  const double theta_touch = std::acos(0.40 / std::numbers::sqrt2) - std::numbers::pi / 4.0;
  CHECK(r.hand_tilt(999) > theta_margin);
  CHECK(r.hand_tilt(999) < theta_touch);
  CHECK(r.hand_lift(999) <= 0.0);
  CHECK(r.hand_lift(999) >= -0.6);
}

TEST_CASE("tosser published: features over a 2000-trajectory set lie within the published ranges",
          "[env][tosser][published][long]") {
  // The published features of the published code's 40,000-trajectory set (ctrl_samples/
  // tosser_features.npz) span range [0.0049, 2.528], altitude [−0.930, 0.663], flips
  // [0.012, 2.936], basket [0.0077, 0.974]. A 2,000-subset of the same distribution exceeds a
  // 40,000-set's maximum with probability 2,000/42,000 ≈ 5 % per bound, so this is a check on one
  // fixed set (seed 1), not on Catch's seed: the published code's bounds on altitude and flips,
  // and the floors the physics sets.
  const tosser env = tosser::published();
  constexpr Eigen::Index n = 2000;
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXd f = dpb::env::generate_trajectory_features(env, n, 1, 1, false);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  REQUIRE(f.rows() == 4);
  REQUIRE(f.cols() == n);
  const Eigen::Vector4d lo = f.rowwise().minCoeff(), hi = f.rowwise().maxCoeff();
  INFO("2,000 trajectories in " << seconds << " s; min " << lo.transpose() << ", max " << hi.transpose());
  CHECK(f.allFinite());
  CHECK(hi(1) <= 0.66);  // maximum altitude
  CHECK(hi(2) <= 2.94);  // flips
  // Floors: the ball is never recorded below its centre's height lying on the ground
  // (0.05 − 1, less the margin 0.001 it may sink into); flips count turns; Φ₃ is in (0, 1].
  CHECK(lo(1) >= -0.951);
  CHECK(lo(2) >= 0.0);
  CHECK(lo(3) > 0.0);
  CHECK(hi(3) <= 1.0);
  // The published set's range bounds hold for this set too.
  CHECK(lo(0) >= 0.0049);
  CHECK(hi(0) <= 2.528);
}

TEST_CASE("tosser: a file with the published code's joint names loads through tosser_names",
          "[env][tosser][published]") {
  const scratch_dir dir("dpb_tosser_names_test");
  const auto file = write_file(dir.path() / "tosser.xml", published_model_with_published_names());

  const tosser ours = tosser::published();
  const tosser theirs = tosser::from_file(file, tosser_names::published_code());
  CHECK(theirs.names() == tosser_names::published_code());
  // The same physics under other names: the same features, bit for bit.
  const std::uint64_t seed = static_cast<std::uint64_t>(Catch::rngSeed());
  for (Eigen::Index i = 0; i < 3; ++i) {
    const std::uint64_t item = dpb::env::item_seed(seed, i);
    CHECK((theirs.sample_features(item).array() == ours.sample_features(item).array()).all());
  }
  // The key records the other names (and the other text's hash).
  CHECK(theirs.parameters() != ours.parameters());
  CHECK_THAT(theirs.parameters(), Catch::Matchers::Contains("; hand_lift=wr_js; hand_tilt=wr_jr; ball_z=ballz; "
                                                            "ball_y=bally; ball_spin=ballx; lift=a1; tilt=a2"));
  CHECK_THAT(ours.parameters(), !Catch::Matchers::Contains("hand_lift="));

  // from_string takes the names too; without them the file's names are not found.
  const tosser from_text = tosser::from_string(published_model_with_published_names(), "renamed",
                                               tosser_names::published_code());
  CHECK(from_text.parameters() == theirs.parameters());
  CHECK_THROWS_AS(tosser::from_file(file), dpb::format_error);
  CHECK_THROWS_WITH(tosser::from_file(file),
                    Catch::Matchers::Contains("the model (" + file.string() + ") has no joint named hand_lift"));
}

TEST_CASE("tosser: bad joint and actuator names are refused with the name and the model",
          "[env][tosser][published][errors]") {
  using Catch::Matchers::Contains;
  const scratch_dir dir("dpb_tosser_bad_names_test");
  const auto file = write_file(dir.path() / "tosser.xml", published_model_with_published_names());
  const std::string model = "(" + file.string() + ")";

  SECTION("an empty name") {
    tosser_names names = tosser_names::published_code();
    names.ball_y.clear();
    CHECK_THROWS_AS(tosser::from_file(file, names), dpb::invalid_argument);
    CHECK_THROWS_WITH(tosser::from_file(file, names),
                      Contains("dpb::env::tosser::from_file: names.ball_y is empty (model " + file.string() + ")"));
    CHECK_THROWS_WITH(tosser::from_string(tosser::published_model(), "text", tosser_names{.tilt = ""}),
                      Contains("dpb::env::tosser::from_string: names.tilt is empty (model text)"));
  }
  SECTION("two joints under one name") {
    tosser_names names = tosser_names::published_code();
    names.ball_z = "wr_js";
    CHECK_THROWS_AS(tosser::from_file(file, names), dpb::invalid_argument);
    CHECK_THROWS_WITH(tosser::from_file(file, names), Contains("names.hand_lift and names.ball_z are both \"wr_js\""));
  }
  SECTION("a name the file does not have") {
    tosser_names names = tosser_names::published_code();
    names.ball_spin = "ball_x";
    CHECK_THROWS_AS(tosser::from_file(file, names), dpb::format_error);
    CHECK_THROWS_WITH(tosser::from_file(file, names),
                      Contains("dpb::env::tosser: the model " + model + " has no joint named ball_x (names.ball_spin)"));
    names = tosser_names::published_code();
    names.lift = "motor1";
    CHECK_THROWS_WITH(tosser::from_file(file, names),
                      Contains("the model " + model + " has no actuator named motor1 (names.lift)"));
  }
  SECTION("a joint of the wrong kind") {
    // hand_lift and hand_tilt swapped: the slide named as the hinge.
    tosser_names names = tosser_names::published_code();
    std::swap(names.hand_lift, names.hand_tilt);
    CHECK_THROWS_AS(tosser::from_file(file, names), dpb::format_error);
    CHECK_THROWS_WITH(tosser::from_file(file, names),
                      Contains("joint wr_jr (names.hand_lift) of the model " + model + " must be a slide"));
  }
  SECTION("actuators swapped") {
    tosser_names names = tosser_names::published_code();
    std::swap(names.lift, names.tilt);
    CHECK_THROWS_AS(tosser::from_file(file, names), dpb::format_error);
    CHECK_THROWS_WITH(tosser::from_file(file, names),
                      Contains("actuator a2 (names.lift) of the model " + model +
                               " must drive joint wr_js (names.hand_lift)"));
  }
  SECTION("the built-in names on a text that has others") {
    CHECK_THROWS_WITH(tosser::from_string(published_model_with_published_names(), "renamed"),
                      Contains("the model (renamed) has no joint named hand_lift"));
  }
}
