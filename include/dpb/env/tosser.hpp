#pragma once
/// \file
/// `dpb::env::tosser`: the Tosser environment of the paper (§6) — a one-armed robot hand tosses a
/// capsule-shaped ball toward two baskets — simulated with MuJoCo. The four features are the
/// ball's horizontal range, its maximum altitude, the number of flips it makes and how close it
/// comes to rest to a basket. Link target `dpb::tosser`. Documented in docs/env/tosser.md.

#include <dpb/core/error.hpp>
#include <dpb/detail/hash.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/env/environment.hpp>
#include <dpb/env/trajectory_store.hpp>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

namespace dpb::env {

/// Deletes an mjModel with mj_deleteModel.
struct mj_model_deleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};

/// Deletes an mjData with mj_deleteData.
struct mj_data_deleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

/// Owns an mjModel.
using mj_model_ptr = std::unique_ptr<mjModel, mj_model_deleter>;

/// Owns an mjData.
using mj_data_ptr = std::unique_ptr<mjData, mj_data_deleter>;

/// One Tosser rollout: the joint positions after each of the 1000 steps, in joint coordinates.
/// Entry k of every vector is the state after step k (k = 0 … 999), at time (k + 1)·timestep.
/// The ball's slides move its body frame along world z and y from its rest frame (world (0, 0, 1)
/// in the built-in model, `tosser::ball_origin`), so world y = ball_y and world z = 1 + ball_z.
struct tosser_rollout {
  Eigen::VectorXd time;        ///< seconds since the start, (k + 1)·timestep
  Eigen::VectorXd ball_y;      ///< ball slide along y (m); negative is toward the baskets
  Eigen::VectorXd ball_z;      ///< ball slide along z (m)
  Eigen::VectorXd ball_angle;  ///< ball hinge about x (rad), not wrapped
  Eigen::VectorXd hand_lift;   ///< hand slide along z (m)
  Eigen::VectorXd hand_tilt;   ///< hand hinge about x (rad)
};

/// Everything about one trajectory of a set: its random inputs, the rollout and Φ.
struct tosser_trajectory {
  Eigen::VectorXd initial_positions;  ///< the 5 initial joint positions
  Eigen::VectorXd controls;           ///< (c₀, c₁, c₂, c₃)
  tosser_rollout rollout;
  Eigen::Vector4d features;
};

namespace detail {

/// mj_loadXML keeps process-wide state (the last model parsed, and the error handlers it installs
/// while compiling), so dpb serialises its own loads.
inline std::mutex& mujoco_load_mutex() {
  static std::mutex m;
  return m;
}

/// A heap-allocated mjVFS (the struct is about 2 MB) that frees its files on destruction.
class mj_vfs {
 public:
  mj_vfs() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }
  mj_vfs(const mj_vfs&) = delete;
  mj_vfs& operator=(const mj_vfs&) = delete;
  ~mj_vfs() { mj_deleteVFS(vfs_.get()); }
  const mjVFS* get() const noexcept { return vfs_.get(); }

  /// Adds a file `name` holding `content`; returns false when MuJoCo refuses it.
  bool add(const char* name, std::string_view content) {
    if (mj_makeEmptyFileVFS(vfs_.get(), name, static_cast<int>(content.size())) != 0) return false;
    const int i = mj_findFileVFS(vfs_.get(), name);
    if (i < 0) return false;
    std::copy(content.begin(), content.end(), static_cast<char*>(vfs_->filedata[i]));
    return true;
  }

 private:
  std::unique_ptr<mjVFS> vfs_;
};

}  // namespace detail

/// The Tosser environment (paper §6; constants as in the batch active preference learning
/// experiments the paper takes it from, the MJCF model written for dpb). Models `environment`.
///
/// Model (`tosser::default_model()`, timestep 0.002 s, Euler integrator, gravity 9.81 m/s²):
/// - a hand: a flat paddle (box 0.12 × 0.32 × 0.02 m, 0.2 kg) at world (0, 0, 0.94) with a
///   vertical slide `hand_lift` (range −0.6 … 0.25 m, damping 10) and a hinge about x `hand_tilt`
///   (range −1.57 … 0.8 rad, rotor inertia 0.05 kg·m², damping 0.2), each driven by a motor of
///   gear 35 with ctrlrange ±1 (actuators `lift`, `tilt`). A positive tilt lowers the paddle's −y
///   end, so the paddle faces the baskets;
/// - a ball: a capsule (radius 0.05, half-length 0.075, 0.1 kg) lying along y, resting on the
///   paddle with its centre at world (0, 0, 1) when every joint is 0, free in the y-z plane
///   through slides `ball_z`, `ball_y` and a hinge about x `ball_spin` (damping 0.01);
/// - the ground (z = 0) and two open boxes ("baskets") centred at world y = −1 and y = −1.5,
///   floor top at z = 0.1, inner half-width 0.2 m, walls up to z = 0.3.
/// Only the ball collides (with the paddle, the ground and the baskets). Contacts with the ground
/// and baskets, and the joint limits, are stiffer than MuJoCo's default (time constant 0.005 s),
/// so a landing ball sinks at most about 1.3 cm into the ground and the motors push the hand
/// little past its ranges; ball-paddle contacts keep the default 0.02 s, so a random start that
/// overlaps the paddle does not shoot the ball away.
///
/// Inputs of a trajectory: the 5 initial joint positions (hand_lift, hand_tilt, ball_z, ball_y,
/// ball_spin), within `initial_lower` … `initial_upper`, and 4 controls c ∈ [−1, 1]⁴. A rollout is
/// 1000 calls of mj_step; before step k the controls are (lift, tilt) = (c₀, c₁) for
/// 150 ≤ k < 175, (c₂, c₃) for 175 ≤ k < 200, and (0, 0) otherwise.
///
/// Features, over the states after steps 200 … 999 (the ball's joint coordinates y, z, angle;
/// T = the state after the last step):
///   Φ₀ horizontal range  = −min y,
///   Φ₁ maximum altitude  = max z,
///   Φ₂ flips             = Σ |angle_{k+1} − angle_k| / 2π,
///   Φ₃ basket            = exp(−3 ‖(min(|y_T + 0.9|, |y_T + 1.4|), z_T + 0.85)‖),
/// the basket targets (y, z) = (−0.9, −0.85) and (−1.4, −0.85) in joint coordinates being a ball
/// lying on a basket floor 0.1 m short of the basket's centre. The features are not rescaled.
///
/// Thread safety: the compiled mjModel is shared read-only between copies; every rollout makes
/// its own mjData, so `rollout`, `trajectory` and `sample_features` may run concurrently.
///
/// MuJoCo's handlers: a model that does not load is reported by mj_loadXML and thrown here as
/// dpb::format_error. Warnings during a rollout (MuJoCo's instability checks) are read from
/// mjData and thrown as dpb::numerical_error; MuJoCo's default warning handler still prints them
/// and appends them to MUJOCO_LOG.TXT. dpb does not replace mju_user_error or mju_user_warning:
/// both are process-wide, and an error handler must not return into MuJoCo. What mj_step raises
/// through mju_error are internal failures such as running out of its preallocated stack, which
/// the built-in model does not come near.
class tosser {
 public:
  /// "tosser", recorded in trajectory caches.
  static constexpr std::string_view name = "tosser";
  static constexpr int steps = 1000;                ///< mj_step calls per rollout
  static constexpr int record_from = 200;           ///< first step whose state enters Φ
  static constexpr int first_phase = 150;           ///< first step with (c₀, c₁)
  static constexpr int second_phase = 175;          ///< first step with (c₂, c₃)
  static constexpr int controls_end = 200;          ///< first step with zero controls again
  static constexpr Eigen::Index initial_count = 5;  ///< initial joint positions per trajectory
  static constexpr Eigen::Index control_count = 4;  ///< controls per trajectory
  /// Names of the joints whose initial positions are the inputs, in input order.
  static constexpr std::array<std::string_view, 5> joint_names = {"hand_lift", "hand_tilt", "ball_z", "ball_y",
                                                                  "ball_spin"};
  /// Bounds of the initial joint positions, in `joint_names` order (sampled uniformly).
  static constexpr std::array<double, 5> initial_lower = {-0.2, -0.785, -0.1, -0.1, -1.5};
  static constexpr std::array<double, 5> initial_upper = {0.2, 0.785, 0.1, -0.07, 1.5};
  /// Bounds of each control (sampled uniformly).
  static constexpr double control_min = -1.0, control_max = 1.0;
  /// The basket targets of Φ₃, in the ball's joint coordinates.
  static constexpr std::array<double, 2> basket_target_y = {-0.9, -1.4};
  static constexpr double basket_target_z = -0.85;
  /// The built-in model's baskets (world coordinates, m): centres, inner half-width, floor top,
  /// wall top.
  static constexpr std::array<double, 2> basket_centre_y = {-1.0, -1.5};
  static constexpr double basket_half_width = 0.2, basket_floor_z = 0.1, basket_wall_z = 0.3;
  /// The built-in model's ball rest frame (world x, y, z): where the ball is when its joints are 0.
  static constexpr std::array<double, 3> ball_origin = {0.0, 0.0, 1.0};
  /// Trajectories in the paper's set: 40,000, paired into K = 20,000 queries.
  static constexpr Eigen::Index paper_set_size = 40000;
  /// Names of Φ₀ … Φ₃, for tables and plots.
  static constexpr std::array<std::string_view, 4> feature_names = {"horizontal_range", "maximum_altitude", "flips",
                                                                    "basket"};

  /// The built-in model, `default_model()`.
  tosser() : tosser(from_string(default_model(), "built-in")) {}

  /// A Tosser on the MJCF text `mjcf` (self-contained: no includes or mesh files). `label` names
  /// the model in messages. The model must have the slide joints hand_lift, ball_z, ball_y, the
  /// hinges hand_tilt, ball_spin, and the actuators lift, tilt.
  /// Throws dpb::format_error with MuJoCo's message when the text does not load.
  static tosser from_string(std::string_view mjcf, std::string_view label = "string") {
    constexpr std::string_view who = "dpb::env::tosser::from_string";
    if (mjcf.empty()) dpb::detail::fail(who, "mjcf is empty");
    std::array<char, 1024> error{};
    mjModel* raw = nullptr;
    {
      const std::lock_guard lock(detail::mujoco_load_mutex());
      detail::mj_vfs vfs;
      if (!vfs.add("tosser.xml", mjcf))
        throw dpb::format_error(
            dpb::detail::message(who, "MuJoCo's virtual file system refused the model (", mjcf.size(), " bytes)"));
      raw = mj_loadXML("tosser.xml", vfs.get(), error.data(), static_cast<int>(error.size()));
      mj_freeLastXML();
    }
    return tosser(mj_model_ptr(raw), std::string(label), dpb::detail::fnv1a64(mjcf), mjcf.size(), error.data());
  }

  /// A Tosser on the MJCF file `model_file` (which may include other files relative to it), with
  /// the joints and actuators `from_string` requires. The features' cache key records a hash of
  /// this file's bytes, not of files it includes.
  /// Throws dpb::invalid_argument when the file cannot be read, dpb::format_error when it does
  /// not load.
  static tosser from_file(const std::filesystem::path& model_file) {
    constexpr std::string_view who = "dpb::env::tosser::from_file";
    std::ifstream in(model_file, std::ios::binary);
    if (!in) dpb::detail::fail(who, "model_file = \"", model_file.string(), "\" cannot be read");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::array<char, 1024> error{};
    mjModel* raw = nullptr;
    {
      const std::lock_guard lock(detail::mujoco_load_mutex());
      raw = mj_loadXML(model_file.string().c_str(), nullptr, error.data(), static_cast<int>(error.size()));
      mj_freeLastXML();
    }
    return tosser(mj_model_ptr(raw), model_file.string(), dpb::detail::fnv1a64(bytes), bytes.size(), error.data());
  }

  /// The built-in MJCF model described in the class comment.
  static std::string_view default_model() noexcept {
    return R"MJCF(<mujoco model="tosser">
  <compiler angle="radian"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  <default>
    <!-- Only the ball collides: world geoms carry bit 1, the paddle bit 2, the ball accepts both.
         Contacts stiffer than MuJoCo's default (time constant 0.005 s, over twice the timestep)
         keep a landing ball from sinking more than about 2 cm into the ground. -->
    <geom friction="1 0.005 0.0001" solref="0.005 1" contype="1" conaffinity="0" rgba="0.6 0.6 0.6 1"/>
    <!-- Joint limits as stiff, so the motors cannot push the hand far past its ranges. -->
    <joint solreflimit="0.005 1"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="3 3 0.1"/>
    <body name="hand" pos="0 0 0.94">
      <joint name="hand_lift" type="slide" axis="0 0 1" limited="true" range="-0.6 0.25" damping="10"/>
      <joint name="hand_tilt" type="hinge" axis="1 0 0" limited="true" range="-1.57 0.8" armature="0.05"
             damping="0.2"/>
      <!-- Ball-paddle contacts keep MuJoCo's default time constant 0.02 s (solmix makes the
           paddle's solref win): a random start that overlaps the paddle pushes the two apart
           gently instead of shooting the ball away before any control. -->
      <geom name="paddle" type="box" size="0.06 0.16 0.01" mass="0.2" contype="2" solref="0.02 1" solmix="1000"/>
    </body>
    <body name="ball" pos="0 0 1">
      <joint name="ball_z" type="slide" axis="0 0 1"/>
      <joint name="ball_y" type="slide" axis="0 1 0"/>
      <joint name="ball_spin" type="hinge" axis="1 0 0" damping="0.01"/>
      <geom name="ball" type="capsule" size="0.05 0.075" quat="0.70710678118654752 0.70710678118654752 0 0"
            mass="0.1" contype="0" conaffinity="3" rgba="0.9 0.4 0.1 1"/>
    </body>
    <geom name="near_floor" type="box" pos="0 -1 0.05" size="0.1 0.2 0.05"/>
    <geom name="near_wall_front" type="box" pos="0 -0.79 0.2" size="0.1 0.01 0.1"/>
    <geom name="near_wall_back" type="box" pos="0 -1.21 0.2" size="0.1 0.01 0.1"/>
    <geom name="far_floor" type="box" pos="0 -1.5 0.05" size="0.1 0.2 0.05"/>
    <geom name="far_wall_front" type="box" pos="0 -1.29 0.2" size="0.1 0.01 0.1"/>
    <geom name="far_wall_back" type="box" pos="0 -1.71 0.2" size="0.1 0.01 0.1"/>
  </worldbody>
  <actuator>
    <motor name="lift" joint="hand_lift" gear="35" ctrllimited="true" ctrlrange="-1 1"/>
    <motor name="tilt" joint="hand_tilt" gear="35" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
)MJCF";
  }

  /// d = 4.
  Eigen::Index dim() const noexcept { return 4; }

  /// The compiled model (shared, read-only).
  const mjModel& model() const noexcept { return *model_; }

  /// Everything that shapes the features, with the sampler: the cache key of a trajectory set.
  /// Records MuJoCo's version and a hash of the model text, so a changed model or simulator
  /// never reuses a cached set.
  std::string parameters() const {
    std::ostringstream p;
    p << "tosser features v1; mujoco " << mj_versionString()
      << "; model fnv1a64=" << dpb::detail::hex_u64(model_hash_) << " bytes=" << model_bytes_ << "; steps=" << steps
      << " record=[" << record_from << "," << steps
      << "); ctrl (c0,c1) steps [" << first_phase << "," << second_phase << "), (c2,c3) [" << second_phase << ","
      << controls_end << "), 0 otherwise; inputs via uniform_real(mt19937_64(item_seed)):";
    for (std::size_t k = 0; k < joint_names.size(); ++k)
      p << " " << joint_names[k] << "~U[" << number(initial_lower[k]) << "," << number(initial_upper[k]) << ")";
    p << ", then c0..c3~U[" << number(control_min) << "," << number(control_max) << ")";
    p << "; features -min y, max z, sum|dangle|/2pi, exp(-3 norm(min(|y+" << number(-basket_target_y[0]) << "|,|y+"
      << number(-basket_target_y[1]) << "|), z+" << number(-basket_target_z) << "))";
    return p.str();
  }

  /// The 1000-step rollout for the initial joint positions `initial_positions` (5, in
  /// `joint_names` order, each within [initial_lower, initial_upper]) and the controls `controls`
  /// (4, each in [−1, 1]; schedule in the class comment).
  /// Throws dpb::invalid_argument naming the argument for a wrong size, a non-finite or an
  /// out-of-bounds value; dpb::numerical_error when MuJoCo flags the simulation as unstable.
  tosser_rollout rollout(const Eigen::Ref<const Eigen::VectorXd>& initial_positions,
                         const Eigen::Ref<const Eigen::VectorXd>& controls) const {
    constexpr std::string_view who = "dpb::env::tosser::rollout";
    check_inputs(who, initial_positions, controls);

    const mj_data_ptr data(mj_makeData(model_.get()));
    if (!data) throw dpb::numerical_error(dpb::detail::message(who, "mj_makeData failed"));
    mjData& d = *data;
    for (Eigen::Index j = 0; j < initial_count; ++j) d.qpos[qpos_[static_cast<std::size_t>(j)]] = initial_positions(j);

    tosser_rollout r;
    r.time.resize(steps);
    r.ball_y.resize(steps);
    r.ball_z.resize(steps);
    r.ball_angle.resize(steps);
    r.hand_lift.resize(steps);
    r.hand_tilt.resize(steps);
    for (int k = 0; k < steps; ++k) {
      double lift = 0.0, tilt = 0.0;
      if (k >= first_phase && k < second_phase) {
        lift = controls(0);
        tilt = controls(1);
      } else if (k >= second_phase && k < controls_end) {
        lift = controls(2);
        tilt = controls(3);
      }
      d.ctrl[lift_] = lift;
      d.ctrl[tilt_] = tilt;
      mj_step(model_.get(), &d);
      r.time(k) = d.time;
      r.hand_lift(k) = d.qpos[qpos_[0]];
      r.hand_tilt(k) = d.qpos[qpos_[1]];
      r.ball_z(k) = d.qpos[qpos_[2]];
      r.ball_y(k) = d.qpos[qpos_[3]];
      r.ball_angle(k) = d.qpos[qpos_[4]];
    }
    check_warnings(who, d);
    return r;
  }

  /// Φ of a rollout: the four features of the class comment over entries 200 … 999.
  /// Requires: a rollout of 1000 steps with finite ball coordinates.
  static Eigen::Vector4d features(const tosser_rollout& r) {
    constexpr std::string_view who = "dpb::env::tosser::features";
    for (const auto& [field, v] : {std::pair<std::string_view, const Eigen::VectorXd*>{"rollout.ball_y", &r.ball_y},
                                   {"rollout.ball_z", &r.ball_z},
                                   {"rollout.ball_angle", &r.ball_angle}}) {
      if (v->size() != steps) dpb::detail::fail(who, field, " has ", v->size(), " entries but needs ", steps);
      dpb::detail::require_finite(who, field, *v);
    }
    const Eigen::Index n = steps - record_from;
    const auto y = r.ball_y.tail(n);
    const auto z = r.ball_z.tail(n);
    const auto angle = r.ball_angle.tail(n);
    const double y_end = y(n - 1), z_end = z(n - 1);
    const double dy = std::min(std::abs(y_end - basket_target_y[0]), std::abs(y_end - basket_target_y[1]));
    const double dz = z_end - basket_target_z;
    Eigen::Vector4d phi;
    phi(0) = -y.minCoeff();
    phi(1) = z.maxCoeff();
    phi(2) = (angle.tail(n - 1) - angle.head(n - 1)).cwiseAbs().sum() / (2.0 * std::numbers::pi);
    phi(3) = std::exp(-3.0 * std::hypot(dy, dz));
    return phi;
  }

  /// Random inputs: the 5 initial positions in `joint_names` order, then c₀ … c₃, each drawn by
  /// uniform_real(rng, lower, upper). Requires: a generator of full 64-bit words (see uniform_real).
  template <std::uniform_random_bit_generator G>
  std::pair<Eigen::VectorXd, Eigen::VectorXd> sample_inputs(G& rng) const {
    Eigen::VectorXd initial(initial_count), c(control_count);
    for (Eigen::Index j = 0; j < initial_count; ++j)
      initial(j) =
          uniform_real(rng, initial_lower[static_cast<std::size_t>(j)], initial_upper[static_cast<std::size_t>(j)]);
    for (Eigen::Index j = 0; j < control_count; ++j) c(j) = uniform_real(rng, control_min, control_max);
    return {std::move(initial), std::move(c)};
  }

  /// The trajectory of an item seed: inputs from std::mt19937_64(item_seed), its rollout and Φ.
  tosser_trajectory trajectory(std::uint64_t item_seed) const {
    std::mt19937_64 rng(item_seed);
    tosser_trajectory t;
    std::tie(t.initial_positions, t.controls) = sample_inputs(rng);
    t.rollout = rollout(t.initial_positions, t.controls);
    t.features = features(t.rollout);
    return t;
  }

  /// Φ of the trajectory of an item seed (= trajectory(item_seed).features). Const, thread-safe.
  Eigen::VectorXd sample_features(std::uint64_t item_seed) const { return trajectory(item_seed).features; }

 private:
  tosser(mj_model_ptr model, std::string label, std::uint64_t hash, std::size_t bytes, const char* error)
      : model_label_(std::move(label)), model_hash_(hash), model_bytes_(bytes) {
    constexpr std::string_view who = "dpb::env::tosser";
    if (!model) {
      std::string text(error);
      while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
      throw dpb::format_error(dpb::detail::message(who, "MuJoCo ", mj_versionString(), " could not load the model (",
                                                   model_label_, "): ", text));
    }
    const mjModel* m = model.get();
    for (std::size_t j = 0; j < joint_names.size(); ++j) {
      const int id = mj_name2id(m, mjOBJ_JOINT, std::string(joint_names[j]).c_str());
      const int wanted = (j == 1 || j == 4) ? mjJNT_HINGE : mjJNT_SLIDE;
      if (id < 0)
        throw dpb::format_error(
            dpb::detail::message(who, "the model (", model_label_, ") has no joint named ", joint_names[j]));
      if (m->jnt_type[id] != wanted)
        throw dpb::format_error(dpb::detail::message(who, "joint ", joint_names[j], " of the model (", model_label_,
                                                     ") must be a ", wanted == mjJNT_HINGE ? "hinge" : "slide"));
      qpos_[j] = m->jnt_qposadr[id];
    }
    lift_ = mj_name2id(m, mjOBJ_ACTUATOR, "lift");
    tilt_ = mj_name2id(m, mjOBJ_ACTUATOR, "tilt");
    if (lift_ < 0 || tilt_ < 0)
      throw dpb::format_error(
          dpb::detail::message(who, "the model (", model_label_, ") needs actuators named lift and tilt"));
    model_ = std::shared_ptr<const mjModel>(std::move(model));
  }

  static void check_inputs(std::string_view who, const Eigen::Ref<const Eigen::VectorXd>& initial,
                           const Eigen::Ref<const Eigen::VectorXd>& controls) {
    if (initial.size() != initial_count)
      dpb::detail::fail(who, "initial_positions has ", initial.size(), " entries but needs ", initial_count,
                        " (hand_lift, hand_tilt, ball_z, ball_y, ball_spin)");
    if (controls.size() != control_count)
      dpb::detail::fail(who, "controls has ", controls.size(), " entries but needs ", control_count,
                        " (c0, c1, c2, c3)");
    for (Eigen::Index j = 0; j < initial_count; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double q = initial(j);
      if (!(q >= initial_lower[k] && q <= initial_upper[k]))
        dpb::detail::fail(who, "initial_positions(", j, ") = ", number(q), " (", joint_names[k], ") must be in [",
                          number(initial_lower[k]), ", ", number(initial_upper[k]), "]");
    }
    for (Eigen::Index j = 0; j < control_count; ++j)
      if (!(controls(j) >= control_min && controls(j) <= control_max))
        dpb::detail::fail(who, "controls(", j, ") = ", number(controls(j)), " must be in [", number(control_min), ", ",
                          number(control_max), "]");
  }

  static void check_warnings(std::string_view who, const mjData& d) {
    static constexpr std::array<std::string_view, mjNWARNING> names = {
        "mjWARN_INERTIA", "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL", "mjWARN_VGEOMFULL",
        "mjWARN_BADQPOS", "mjWARN_BADQVEL",     "mjWARN_BADQACC",   "mjWARN_BADCTRL"};
    for (int w = 0; w < mjNWARNING; ++w)
      if (d.warning[w].number > 0)
        throw dpb::numerical_error(dpb::detail::message(who, "MuJoCo raised ", names[static_cast<std::size_t>(w)], " (",
                                                        d.warning[w].number, " times, last info ",
                                                        d.warning[w].lastinfo, "): the simulation is unstable"));
  }

  /// The shortest text that reads back as exactly x.
  static std::string number(double x) { return dpb::detail::shortest_decimal(x); }

  std::shared_ptr<const mjModel> model_;
  std::string model_label_;
  std::uint64_t model_hash_ = 0;
  std::size_t model_bytes_ = 0;
  std::array<int, 5> qpos_{};
  int lift_ = -1;
  int tilt_ = -1;
};

static_assert(environment<tosser>);

}  // namespace dpb::env
