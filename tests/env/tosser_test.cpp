#include <dpb/env/tosser.hpp>
#include <dpb/env/trajectory_store.hpp>

#include "tosser_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using dpb::env::tosser;

/// Copy of the built-in model text with the first occurrence of `from` replaced by `to`.
std::string edited_model(const std::string& from, const std::string& to) {
  std::string xml(tosser::default_model());
  const auto at = xml.find(from);
  REQUIRE(at != std::string::npos);
  xml.replace(at, from.size(), to);
  return xml;
}

using dpb_test::vec;

/// Initial joint positions that put the ball at rest on the paddle: paddle tilted by `a` (hand
/// at lift 0), ball turned by `a` so it lies flat on it, its centre at y = −0.08. The paddle's top
/// face is 0.01 above the hinge (world z 0.94) and the ball's centre a radius 0.05 above that face,
/// so the centre sits at R(a)·(y_p, 0.06) from the hinge; y_p is chosen so its world y is −0.08.
Eigen::VectorXd resting_on_paddle(double a) {
  const double y_p = (-0.08 + 0.06 * std::sin(a)) / std::cos(a);
  const double z_world = 0.94 + y_p * std::sin(a) + 0.06 * std::cos(a);
  return vec({0.0, a, z_world - 1.0, -0.08, a});
}

using dpb_test::message_of;

/// Catch's --rng-seed picks the item seeds, so a failure reruns with the seed it printed.
std::uint64_t set_seed() { return static_cast<std::uint64_t>(Catch::rngSeed()); }

/// Changes the working directory for one scope: MuJoCo's warning handler appends to
/// MUJOCO_LOG.TXT in the working directory.
class scoped_cwd {
 public:
  explicit scoped_cwd(const std::filesystem::path& dir) : old_(std::filesystem::current_path()) {
    std::filesystem::create_directories(dir);
    std::filesystem::current_path(dir);
  }
  ~scoped_cwd() { std::filesystem::current_path(old_); }
  scoped_cwd(const scoped_cwd&) = delete;
  scoped_cwd& operator=(const scoped_cwd&) = delete;

 private:
  std::filesystem::path old_;
};

}  // namespace

TEST_CASE("tosser: the built-in model loads and encodes the published constants", "[env][tosser]") {
  const tosser env;
  const mjModel& m = env.model();
  CHECK(m.nq == 5);
  CHECK(m.nv == 5);
  CHECK(m.nu == 2);
  CHECK(m.opt.timestep == 0.002);

  auto joint = [&](const char* name) {
    const int id = mj_name2id(&m, mjOBJ_JOINT, name);
    REQUIRE(id >= 0);
    return id;
  };
  const int lift = joint("hand_lift"), tilt = joint("hand_tilt"), spin = joint("ball_spin");
  const int bz = joint("ball_z"), by = joint("ball_y");
  CHECK(m.jnt_type[lift] == mjJNT_SLIDE);
  CHECK(m.jnt_type[tilt] == mjJNT_HINGE);
  CHECK(m.jnt_type[bz] == mjJNT_SLIDE);
  CHECK(m.jnt_type[by] == mjJNT_SLIDE);
  CHECK(m.jnt_type[spin] == mjJNT_HINGE);
  // The facts: slide range −0.6..0.25 with damping 10, hinge range −1.57..0.8, ball hinge
  // damping 0.01, slides along z and y, hinges about x.
  CHECK(m.jnt_range[2 * lift] == -0.6);
  CHECK(m.jnt_range[2 * lift + 1] == 0.25);
  CHECK(m.dof_damping[m.jnt_dofadr[lift]] == 10.0);
  CHECK(m.jnt_range[2 * tilt] == -1.57);
  CHECK(m.jnt_range[2 * tilt + 1] == 0.8);
  CHECK(m.dof_damping[m.jnt_dofadr[spin]] == 0.01);
  for (const int j : {lift, bz})
    CHECK((m.jnt_axis[3 * j] == 0 && m.jnt_axis[3 * j + 1] == 0 && m.jnt_axis[3 * j + 2] == 1));
  CHECK((m.jnt_axis[3 * by] == 0 && m.jnt_axis[3 * by + 1] == 1 && m.jnt_axis[3 * by + 2] == 0));
  for (const int j : {tilt, spin})
    CHECK((m.jnt_axis[3 * j] == 1 && m.jnt_axis[3 * j + 1] == 0 && m.jnt_axis[3 * j + 2] == 0));

  // Both motors: gear 35, ctrlrange ±1.
  for (const char* name : {"lift", "tilt"}) {
    const int a = mj_name2id(&m, mjOBJ_ACTUATOR, name);
    REQUIRE(a >= 0);
    CHECK(m.actuator_gear[6 * a] == 35.0);
    CHECK(m.actuator_ctrllimited[a] == 1);
    CHECK(m.actuator_ctrlrange[2 * a] == -1.0);
    CHECK(m.actuator_ctrlrange[2 * a + 1] == 1.0);
  }

  // The ball: capsule of radius 0.05 and half-length 0.075, rest frame at world (0, 0, 1).
  const int ball = mj_name2id(&m, mjOBJ_GEOM, "ball");
  REQUIRE(ball >= 0);
  CHECK(m.geom_type[ball] == mjGEOM_CAPSULE);
  CHECK(m.geom_size[3 * ball] == 0.05);
  CHECK(m.geom_size[3 * ball + 1] == 0.075);
  const int ball_body = m.geom_bodyid[ball];
  CHECK(m.body_pos[3 * ball_body + 1] == tosser::ball_origin[1]);
  CHECK(m.body_pos[3 * ball_body + 2] == tosser::ball_origin[2]);

  // Basket floors centred at world y = −1 and −1.5, as the documented constants say.
  for (std::size_t b = 0; b < 2; ++b) {
    const int floor = mj_name2id(&m, mjOBJ_GEOM, b == 0 ? "near_floor" : "far_floor");
    REQUIRE(floor >= 0);
    CHECK(m.geom_pos[3 * floor + 1] == Approx(std::array{-1.0, -1.5}[b]).margin(1e-12));
    CHECK(m.geom_pos[3 * floor + 1] == Approx(tosser::basket_centre_y[b]).margin(1e-12));
    CHECK(m.geom_pos[3 * floor + 2] + m.geom_size[3 * floor + 2] == Approx(tosser::basket_floor_z).margin(1e-12));
    CHECK(m.geom_size[3 * floor + 1] == Approx(tosser::basket_half_width).margin(1e-12));
  }

  CHECK(env.dim() == 4);
  CHECK(tosser::name == "tosser");
  STATIC_REQUIRE(dpb::env::environment<tosser>);
}

TEST_CASE("tosser: a model that does not load throws format_error with MuJoCo's message", "[env][tosser][errors]") {
  SECTION("malformed XML") {
    const std::string xml = edited_model("size=\"0.05 0.075\"", "size=\"0.05 x\"");
    CHECK_THAT(message_of<dpb::format_error>([&] { tosser::from_string(xml, "broken"); }),
               Catch::Matchers::Contains("could not load the model (broken)") &&
                   Catch::Matchers::Contains("XML Error") && Catch::Matchers::Contains("size"));
  }
  SECTION("not XML at all") {
    CHECK_THAT(message_of<dpb::format_error>([&] { tosser::from_string("<mujoco><worldbody>", "truncated"); }),
               Catch::Matchers::Contains("could not load the model (truncated)"));
  }
  SECTION("a model MuJoCo rejects while compiling") {
    // An inverted joint range parses but does not compile.
    const std::string xml = edited_model("range=\"-0.6 0.25\"", "range=\"0.25 -0.6\"");
    CHECK_THAT(message_of<dpb::format_error>([&] { tosser::from_string(xml); }),
               Catch::Matchers::Contains("range") && Catch::Matchers::Contains("hand_lift"));
  }
  SECTION("a model without the joints the rollout drives") {
    const std::string xml = edited_model("name=\"ball_spin\"", "name=\"ball_roll\"");
    CHECK_THAT(message_of<dpb::format_error>([&] { tosser::from_string(xml); }),
               Catch::Matchers::Contains("no joint named ball_spin"));
  }
  SECTION("a joint of the wrong kind") {
    const std::string xml = edited_model("name=\"ball_y\" type=\"slide\"", "name=\"ball_y\" type=\"hinge\"");
    CHECK_THAT(message_of<dpb::format_error>([&] { tosser::from_string(xml); }),
               Catch::Matchers::Contains("joint ball_y") && Catch::Matchers::Contains("must be a slide"));
  }
  SECTION("a model without the actuators") {
    const std::string xml = edited_model("name=\"tilt\"", "name=\"twist\"");
    CHECK_THAT(message_of<dpb::format_error>([&] { tosser::from_string(xml); }),
               Catch::Matchers::Contains("has no actuator named tilt"));
  }
  SECTION("an empty string") {
    CHECK_THAT(message_of<dpb::invalid_argument>([&] { tosser::from_string(""); }),
               Catch::Matchers::Contains("mjcf is empty"));
  }
  SECTION("a file that does not exist") {
    CHECK_THAT(message_of<dpb::invalid_argument>([&] { tosser::from_file("/nonexistent/tosser.xml"); }),
               Catch::Matchers::Contains("model_file = \"/nonexistent/tosser.xml\""));
  }
}

TEST_CASE("tosser: a model file gives the same features and cache key as the same text", "[env][tosser]") {
  const auto dir = std::filesystem::temp_directory_path() / "dpb_tosser_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "tosser.xml";
  {
    std::ofstream out(file, std::ios::binary);
    out << tosser::default_model();
  }
  const tosser built_in;
  const tosser from_file = tosser::from_file(file);
  CHECK(from_file.parameters() == built_in.parameters());
  const std::uint64_t seed = dpb::env::item_seed(set_seed(), 0);
  CHECK((from_file.sample_features(seed).array() == built_in.sample_features(seed).array()).all());

  // Any change to the model changes the cache key.
  const tosser heavier = tosser::from_string(edited_model("mass=\"0.1\"", "mass=\"0.2\""));
  CHECK(heavier.parameters() != built_in.parameters());
  CHECK_THAT(built_in.parameters(), Catch::Matchers::Contains(std::string("mujoco ") + mj_versionString()));
  std::filesystem::remove_all(dir);
}

TEST_CASE("tosser: a zero-control rollout is deterministic and matches the hand's free fall", "[env][tosser]") {
  // Ball resting on the level paddle, hand at lift 0, no control at any step.
  const Eigen::VectorXd initial = resting_on_paddle(0.0);
  const Eigen::VectorXd controls = Eigen::VectorXd::Zero(4);
  const tosser a;
  const tosser b = tosser::from_string(tosser::default_model());
  const auto r1 = a.rollout(initial, controls);
  const auto r2 = a.rollout(initial, controls);
  const auto r3 = b.rollout(initial, controls);
  for (const auto* r : {&r2, &r3}) {
    // Bit-identical, not merely close.
    CHECK((r->ball_y.array() == r1.ball_y.array()).all());
    CHECK((r->ball_z.array() == r1.ball_z.array()).all());
    CHECK((r->ball_angle.array() == r1.ball_angle.array()).all());
    CHECK((r->hand_lift.array() == r1.hand_lift.array()).all());
    CHECK((r->hand_tilt.array() == r1.hand_tilt.array()).all());
  }
  REQUIRE(r1.time.size() == tosser::steps);
  CHECK(r1.time(0) == Approx(0.002));
  CHECK(r1.time(999) == Approx(2.0));

  // Without control the hand sinks under its weight and the ball's (0.2 + 0.1 kg) against the
  // slide's damping b = 10: v(t) = −(m g / b)(1 − e^{−t/τ}), τ = m / b = 0.03 s, so
  //   lift(t) = −(m g / b)(t − τ(1 − e^{−t/τ})).
  // Euler's transient error is about dt/τ of the transient's τ·mg/b ≈ 9 mm, i.e. < 1 mm; the
  // soft contact that carries the ball adds a fraction of a millimetre: tolerance 2 mm.
  const double m = 0.3, g = 9.81, damping = 10.0, tau = m / damping, v = m * g / damping;
  for (const Eigen::Index k : {Eigen::Index{149}, Eigen::Index{499}}) {
    const double t = 0.002 * static_cast<double>(k + 1);
    const double expected = -v * (t - tau * (1.0 - std::exp(-t / tau)));
    INFO("step " << k << ": lift " << r1.hand_lift(k) << ", free fall " << expected);
    CHECK(std::abs(r1.hand_lift(k) - expected) < 2e-3);
  }
}

TEST_CASE("tosser: features lie in their physical ranges and match their definitions", "[env][tosser]") {
  const tosser env;
  const std::uint64_t seed = set_seed();
  // The ball's centre stays a radius (0.05) above the ground (world z = 0), i.e. ball_z ≥ −0.95,
  // less what MuJoCo's soft contacts let it sink: a critically damped contact of time constant
  // τ = 0.005 s (the model's solref) struck at speed v sinks about v·τ/e, and a ball falling from
  // 5 m (above the highest tosses) lands at ≤ 9.9 m/s, so ≈ 1.8 cm: 2 cm allowed.
  const double lowest = -0.95 - 0.02;
  for (Eigen::Index i = 0; i < 200; ++i) {
    const auto t = env.trajectory(dpb::env::item_seed(seed, i));
    const auto& r = t.rollout;
    const auto& phi = t.features;
    INFO("item " << i << ": features " << phi.transpose());

    // Brute force over the recorded steps 200 … 999, written independently of the header.
    double min_y = r.ball_y(200), max_z = r.ball_z(200), turned = 0.0;
    for (int k = 200; k < 1000; ++k) {
      min_y = std::min(min_y, r.ball_y(k));
      max_z = std::max(max_z, r.ball_z(k));
      if (k > 200) turned += std::abs(r.ball_angle(k) - r.ball_angle(k - 1));
      CHECK(r.ball_z(k) >= lowest);
    }
    const double y_end = r.ball_y(999), z_end = r.ball_z(999);
    const double to_near = std::abs(y_end + 0.9), to_far = std::abs(y_end + 1.4);
    const double dy = to_near < to_far ? to_near : to_far, dz = z_end + 0.85;
    CHECK(phi(0) == Approx(-min_y).margin(1e-15));
    CHECK(phi(1) == Approx(max_z).margin(1e-15));
    CHECK(phi(2) == Approx(turned / (2.0 * std::numbers::pi)).epsilon(1e-12).margin(1e-15));
    CHECK(phi(3) == Approx(std::exp(-3.0 * std::sqrt(dy * dy + dz * dz))).epsilon(1e-12));

    CHECK(phi(0) >= -y_end);  // the range is at least where the ball ends
    CHECK(phi(1) >= z_end);   // the peak is at least where it ends
    CHECK(phi(1) >= lowest);
    CHECK(phi(2) >= 0.0);
    CHECK(phi(3) > 0.0);
    CHECK(phi(3) <= 1.0);
    CHECK(phi.allFinite());
    CHECK((t.features.array() == env.sample_features(dpb::env::item_seed(seed, i)).array()).all());
  }
}

TEST_CASE("tosser: a toss toward a basket scores higher on the basket feature than one away", "[env][tosser]") {
  const tosser env;
  // Both tosses start with the ball lying at rest on the level paddle, and the two are mirror
  // images in the tilt motor:
  // - toward: c₁ = +1 turns the paddle to its 0.8 rad limit during steps 150–174, lowering its −y
  //   end so that it faces the baskets with the ball on it; then the lift motor raises the hand
  //   at full force (c₂ = 1) while the tilt motor swings the low end back up (c₃ = −0.5), a
  //   catapult flick that throws the ball up and toward −y, about a metre;
  // - away: c₁ = −1 turns the paddle to face +y, and the same lift with c₃ = +0.5 throws the ball
  //   behind the hand.
  const Eigen::VectorXd initial = resting_on_paddle(0.0);
  const auto toward = env.rollout(initial, vec({0.0, 1.0, 1.0, -0.5}));
  const auto away = env.rollout(initial, vec({0.0, -1.0, 1.0, 0.5}));
  const Eigen::Vector4d phi_toward = tosser::features(toward), phi_away = tosser::features(away);
  const double y_toward = toward.ball_y(999), z_toward = toward.ball_z(999), y_away = away.ball_y(999);
  INFO("toward ends at (y, z) = (" << y_toward << ", " << z_toward << "), basket " << phi_toward(3));
  INFO("away ends at (y, z) = (" << y_away << ", " << away.ball_z(999) << "), basket " << phi_away(3));

  // The toward toss ends inside the near basket (inner walls at y = −1.2 and −0.8) on its floor
  // (top at world z 0.1: a ball lying flat has its centre at 0.15, standing upright at 0.225;
  // ball_z = world z − 1; up to 2 cm of contact penetration as in the range test).
  CHECK(y_toward > -1.2);
  CHECK(y_toward < -0.8);
  CHECK(z_toward > -0.87);
  CHECK(z_toward < -0.775);
  // Then |y + 0.9| ≤ 0.3 − 0.05 (the centre is a radius inside a wall) and |z + 0.85| ≤ 0.075, so
  // basket ≥ exp(−3·hypot(0.25, 0.075)) ≈ 0.457.
  CHECK(phi_toward(3) >= std::exp(-3.0 * std::hypot(0.25, 0.075)));
  // The away toss ends behind the hand (y > 0), ≥ 0.9 from either target: basket ≤ exp(−2.7).
  CHECK(y_away > 0.0);
  CHECK(phi_away(3) <= std::exp(-2.7));
  CHECK(phi_toward(3) > phi_away(3));
  // And it flew farther toward the baskets.
  CHECK(phi_toward(0) > phi_away(0));
}

TEST_CASE("tosser: bad input is rejected with the argument's name", "[env][tosser][errors]") {
  const tosser env;
  const Eigen::VectorXd initial = resting_on_paddle(0.0);
  const Eigen::VectorXd controls = Eigen::VectorXd::Zero(4);
  using Catch::Matchers::Contains;

  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(initial.head(4), controls); }),
             Contains("dpb::env::tosser::rollout") && Contains("initial_positions has 4 entries but needs 5"));
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(initial, Eigen::VectorXd::Zero(5)); }),
             Contains("controls has 5 entries but needs 4"));

  Eigen::VectorXd out = initial;
  out(3) = -0.05;  // ball_y must lie in [−0.1, −0.07]
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(out, controls); }),
             Contains("initial_positions(3) = -0.05 (ball_y) must be in [-0.1, -0.07]"));
  out = initial;
  out(1) = 0.8;  // hand_tilt's sampling bound is 0.785, inside the joint's 0.8 range
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(out, controls); }),
             Contains("initial_positions(1) = 0.8 (hand_tilt) must be in [-0.785, 0.785]"));
  out = initial;
  out(0) = std::nan("");
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(out, controls); }),
             Contains("initial_positions(0) = nan") && Contains("hand_lift"));

  Eigen::VectorXd bad = controls;
  bad(2) = 1.5;
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(initial, bad); }),
             Contains("controls(2) = 1.5 must be in [-1, 1]"));
  bad = controls;
  bad(3) = std::numeric_limits<double>::infinity();
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(initial, bad); }), Contains("controls(3) = inf"));
  bad(3) = std::nan("");
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { env.rollout(initial, bad); }), Contains("controls(3) = nan"));

  dpb::env::tosser_rollout short_rollout = env.rollout(initial, controls);
  short_rollout.ball_y.conservativeResize(999);
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { tosser::features(short_rollout); }),
             Contains("rollout.ball_y has 999 entries but needs 1000"));
  dpb::env::tosser_rollout nan_rollout = env.rollout(initial, controls);
  nan_rollout.ball_angle(500) = std::nan("");
  CHECK_THAT(message_of<dpb::invalid_argument>([&] { tosser::features(nan_rollout); }),
             Contains("rollout.ball_angle(500, 0) = nan"));
}

TEST_CASE("tosser: an unstable simulation is reported as numerical_error", "[env][tosser][errors]") {
  // A motor of gear 1e30 makes qacc overflow; MuJoCo flags mjWARN_BADQACC and resets the state.
  // Its default warning handler appends to MUJOCO_LOG.TXT in the working directory: use a
  // scratch one.
  const auto dir = std::filesystem::temp_directory_path() / "dpb_tosser_unstable";
  const scoped_cwd cwd(dir);
  const tosser env = tosser::from_string(edited_model("gear=\"35\"", "gear=\"1e30\""), "unstable");
  CHECK_THAT(message_of<dpb::numerical_error>([&] {
               env.rollout(resting_on_paddle(0.0), vec({1.0, 0.0, 1.0, 0.0}));
             }),
             Catch::Matchers::Contains("mjWARN_BADQACC") && Catch::Matchers::Contains("unstable"));
}

TEST_CASE("tosser: trajectory sets are the same for any thread count", "[env][tosser]") {
  const tosser env;
  const std::uint64_t seed = set_seed();
  const Eigen::MatrixXd one = dpb::env::generate_trajectory_features(env, 24, seed, 1, false);
  const Eigen::MatrixXd two = dpb::env::generate_trajectory_features(env, 24, seed, 2, false);
  CHECK((one.array() == two.array()).all());

  // A copy shares the compiled model and may run at the same time as the original.
  const tosser copy = env;
  Eigen::VectorXd from_thread;
  std::thread worker([&] { from_thread = copy.sample_features(dpb::env::item_seed(seed, 3)); });
  const Eigen::VectorXd here = env.sample_features(dpb::env::item_seed(seed, 3));
  worker.join();
  CHECK((here.array() == from_thread.array()).all());
  CHECK((here.array() == one.col(3).array()).all());
}

TEST_CASE("tosser: a rollout after a failed one or between another model's equals a plain one", "[env][tosser]") {
  // A failed rollout leaves its mjData with warnings raised and a state MuJoCo reset mid-run;
  // nothing of it may reach the next rollout, whether that runs on a new mjData or on one re-used
  // through mj_resetData. Each result is compared bit for bit with dpb_test::plain_rollout, which
  // makes a new mjData.
  const auto dir = std::filesystem::temp_directory_path() / "dpb_tosser_reuse";
  const scoped_cwd cwd(dir);
  const tosser unstable = tosser::from_string(edited_model("gear=\"35\"", "gear=\"1e30\""), "unstable");
  const Eigen::VectorXd initial = resting_on_paddle(0.0);
  // Zero controls never meet the huge gear (0 · 1e30 = 0), so this rollout is stable.
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(4);
  const Eigen::VectorXd toss = vec({1.0, 0.0, 1.0, 0.0});
  CHECK_THROWS_AS(unstable.rollout(initial, toss), dpb::numerical_error);
  CHECK(dpb_test::same_bits(unstable.rollout(initial, still), dpb_test::plain_rollout(unstable, initial, still)));
  CHECK_THROWS_AS(unstable.rollout(initial, toss), dpb::numerical_error);

  // Two models and a copy of one, interleaved.
  const tosser env;
  const tosser copy = env;
  const tosser published = tosser::published();
  const std::uint64_t seed = set_seed();
  for (Eigen::Index i = 0; i < 6; ++i) {
    const tosser& e = i % 3 == 0 ? env : i % 3 == 1 ? published : copy;
    const auto t = e.trajectory(dpb::env::item_seed(seed, i));
    INFO("item " << i);
    CHECK(dpb_test::same_bits(t.rollout, dpb_test::plain_rollout(e, t.initial_positions, t.controls)));
  }
}
