#pragma once
/// \file
/// `dpb::env::tosser`: the Tosser environment of the paper (§6) — a one-armed robot hand tosses a
/// capsule-shaped ball toward two baskets — simulated with MuJoCo. The four features are the
/// ball's horizontal range, its maximum altitude, the number of flips it makes and how close it
/// comes to rest to a basket. Link target `dpb::tosser`. Documented in docs/env/tosser.md.

#include <dpb/core/error.hpp>
#include <dpb/detail/hash.hpp>
#include <dpb/detail/text.hpp>
#include <dpb/env/detail/mujoco.hpp>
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

/// The names a Tosser model gives the joints and actuators dpb drives and reads, one member per
/// role. The defaults are dpb's own names, those of both built-in models; a model file written
/// with other names loads through `tosser::from_file(path, names)` without renaming, e.g.
/// `tosser_names::published_code()` for the file published with the paper's code.
struct tosser_names {
  std::string hand_lift = "hand_lift";  ///< slide joint of the hand along z
  std::string hand_tilt = "hand_tilt";  ///< hinge joint of the hand about x
  std::string ball_z = "ball_z";        ///< slide joint of the ball along z
  std::string ball_y = "ball_y";        ///< slide joint of the ball along y
  std::string ball_spin = "ball_spin";  ///< hinge joint of the ball about x
  std::string lift = "lift";            ///< actuator on the hand_lift joint
  std::string tilt = "tilt";            ///< actuator on the hand_tilt joint

  /// The names in `mujoco_xmls/tosser.xml` of the published code (jenior97/DPB at 56a57f1).
  static tosser_names published_code() { return {"wr_js", "wr_jr", "ballz", "bally", "ballx", "a1", "a2"}; }

  bool operator==(const tosser_names&) const = default;
};

/// The Tosser environment (paper §6; constants as in the batch active preference learning
/// experiments the paper takes it from). Models `environment`.
///
/// Two models are built in, and a third may come from a file or string:
/// - `tosser()`: dpb's own model, `default_model()`, described next;
/// - `tosser::published()`: the physical parameters of the model published with the paper's code,
///   `published_model()` (a hand hung on a post, an upright ball 1.7 kg, contacts with a 1 mm
///   margin, PGS with 50 iterations; described at that function and in docs/env/tosser.md);
/// - `from_file`/`from_string`: any model with the joints and actuators `tosser_names` lists.
/// All share the inputs, the control schedule and the features below.
///
/// dpb's model (`tosser::default_model()`, timestep 0.002 s, Euler integrator, gravity 9.81 m/s²):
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
  /// The roles of the joints whose initial positions are the inputs, in input order; also the
  /// joints' names in both built-in models (another model's names come from `tosser_names`).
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
  /// The same for `published_model()`: world y = −0.08 + ball_y, z = 1 + ball_z.
  static constexpr std::array<double, 3> published_ball_origin = {0.0, -0.08, 1.0};
  /// Trajectories in the paper's set: 40,000, paired into K = 20,000 queries.
  static constexpr Eigen::Index paper_set_size = 40000;
  /// Names of Φ₀ … Φ₃, for tables and plots.
  static constexpr std::array<std::string_view, 4> feature_names = {"horizontal_range", "maximum_altitude", "flips",
                                                                    "basket"};

  /// dpb's model, `default_model()`.
  tosser() : tosser(from_string(default_model(), "built-in")) {}

  /// A Tosser on `published_model()`, the physical parameters of the published code's model.
  static tosser published() { return from_string(published_model(), "published"); }

  /// A Tosser on the MJCF text `mjcf` (self-contained: no includes or mesh files). `label` names
  /// the model in messages. The model must have the slide joints `names.hand_lift`,
  /// `names.ball_z`, `names.ball_y`, the hinges `names.hand_tilt`, `names.ball_spin`, and the
  /// actuators `names.lift` and `names.tilt` on the joints hand_lift and hand_tilt name.
  /// Throws dpb::invalid_argument for an empty or repeated name in `names`, dpb::format_error
  /// with MuJoCo's message when the text does not load, and dpb::format_error naming the model
  /// and the name when a joint or actuator is missing or of the wrong kind.
  static tosser from_string(std::string_view mjcf, std::string_view label = "string", const tosser_names& names = {}) {
    constexpr std::string_view who = "dpb::env::tosser::from_string";
    if (mjcf.empty()) dpb::detail::fail(who, "mjcf is empty");
    check_names(who, names, label);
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
    return tosser(mj_model_ptr(raw), std::string(label), dpb::detail::fnv1a64(mjcf), mjcf.size(), error.data(),
                  names);
  }

  /// A Tosser on the MJCF file `model_file` (which may include other files relative to it), with
  /// the joints and actuators `from_string` requires, found under `names`. The features' cache
  /// key records a hash of this file's bytes (not of files it includes) and any name that differs
  /// from dpb's. The published code's file loads with `tosser_names::published_code()`.
  /// Throws dpb::invalid_argument when the file cannot be read or `names` has an empty or
  /// repeated name, dpb::format_error when the file does not load or lacks a named joint or
  /// actuator.
  static tosser from_file(const std::filesystem::path& model_file, const tosser_names& names = {}) {
    constexpr std::string_view who = "dpb::env::tosser::from_file";
    check_names(who, names, model_file.string());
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
    return tosser(mj_model_ptr(raw), model_file.string(), dpb::detail::fnv1a64(bytes), bytes.size(), error.data(),
                  names);
  }

  /// dpb's MJCF model, described in the class comment.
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

  /// The physical parameters of the Tosser model published with the paper's code (jenior97/DPB at
  /// 56a57f1, `mujoco_xmls/tosser.xml`), written for dpb with dpb's joint and actuator names; the
  /// source of every value is in docs/env/tosser.md, "The published model".
  /// - timestep 0.002 s, Euler, PGS solver with 50 iterations, gravity 9.81 m/s²; every geom
  ///   collides with every other, friction 1, condim 3 (1 on the baskets), margin 1 mm,
  ///   solref (0.02, 1), solimp (0.8, 0.8, 0.01); masses from the geoms at 1000 kg/m³;
  /// - a post: capsule of radius 0.02 along z from the ground to z = 1 at y = 0;
  /// - a hand (0.308 kg) pivoting at (0, 0, 0.7) on the post: a capsule of radius 0.02 from the
  ///   pivot to (0, −0.1, 0.6) and on to (0, −0.15, 0.6); `hand_lift` slides along z (range
  ///   −0.6 … 0.25 m, damping 10), `hand_tilt` turns about x at the pivot (range −1.57 … 0.8 rad,
  ///   damping 1); motors `lift` and `tilt` of gear 35 and ctrlrange ±1;
  /// - a ball (1.70 kg): a capsule of radius 0.05 and half-length 0.075 standing along z, centred
  ///   at (0, −0.08, 1) when its joints are 0 (`published_ball_origin`); `ball_z`, `ball_y`,
  ///   `ball_spin` unlimited, damping 0.01 each;
  /// - the ground (z = 0) and two baskets centred at y = −1 and −1.5: a floor capsule (radius
  ///   0.02, half-length 0.08) at z = 0.02 along y, and walls (radius 0.02, half-length 0.1)
  ///   centred 0.1 either side at z = 0.12, each leaning 0.2 rad outward.
  /// The hand's pivot lies on the post's axis, so MuJoCo keeps a contact of depth 0.04 between
  /// the two throughout; as in the published file, it slows the hand's slide.
  static std::string_view published_model() noexcept {
    return R"MJCF(<mujoco model="tosser, published parameters">
  <!-- The physical parameters of the Tosser model published with the paper's code (jenior97/DPB,
       mujoco_xmls/tosser.xml), in dpb's names. Visual settings, sites and sensors are left out:
       they do not change the motion. The body tree and frames are kept, because MuJoCo orders
       contacts and rounds positions by them; under MuJoCo 2.2.2 this model and the published
       file give bit-identical rollouts. -->
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler" solver="PGS" iterations="50"/>
  <default>
    <!-- Joints are limited unless they say otherwise, with damping 1 and no rotor inertia. -->
    <joint limited="true" damping="1" armature="0"/>
    <!-- Every geom collides with every other; masses and inertias come from the geoms at
         1000 kg/m^3. Contacts take effect 1 mm before touching, with a time constant of 0.02 s,
         critical damping and a constant impedance of 0.8. -->
    <geom density="1000" contype="1" conaffinity="1" condim="3" friction="1 0.005 0.0001" margin="0.001"
          solref="0.02 1" solimp="0.8 0.8 0.01"/>
    <motor gear="35" ctrllimited="true" ctrlrange="-1 1"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" pos="0 -1 0" size="1.5 3 0.125"/>
    <!-- A fixed mount: the post (from the ground to z = 1) and, hung on it, the hand. -->
    <body name="mount">
      <geom name="post" type="capsule" pos="0 0 0.5" size="0.02 0.5"/>
      <!-- The hand pivots at (0, 0, 0.7), on the post's axis: a slope down to (0, -0.1, 0.6) and
           a ledge on to (0, -0.15, 0.6), both of radius 0.02. -->
      <body name="hand">
        <joint name="hand_lift" type="slide" pos="0 0 0.7" axis="0 0 1" range="-0.6 0.25" damping="10"/>
        <joint name="hand_tilt" type="hinge" pos="0 0 0.7" axis="1 0 0" range="-1.57 0.8"/>
        <geom name="hand_slope" type="capsule" size="0.02" fromto="0 0 0.7 0 -0.1 0.6"/>
        <geom name="hand_ledge" type="capsule" size="0.02" fromto="0 -0.1 0.6 0 -0.15 0.6"/>
      </body>
    </body>
    <!-- The ball stands along z, its centre at (0, -0.08, 1) when its joints are 0; it moves in
         the y-z plane without limits. -->
    <body name="ball" pos="0 -0.08 1">
      <joint name="ball_z" type="slide" axis="0 0 1" limited="false" damping="0.01"/>
      <joint name="ball_y" type="slide" axis="0 1 0" limited="false" damping="0.01"/>
      <joint name="ball_spin" type="hinge" axis="1 0 0" limited="false" damping="0.01"/>
      <geom name="ball" type="capsule" size="0.05 0.075"/>
    </body>
    <!-- Two frictionless baskets: a floor bar along y (turned 1.57 rad about x) and two walls
         leaning 0.2 rad outward. -->
    <body name="near_basket" pos="0 -1 0">
      <geom name="near_wall_back" type="capsule" size="0.02 0.1" pos="0 -0.1 0.12" axisangle="1 0 0 0.2" condim="1"/>
      <geom name="near_wall_front" type="capsule" size="0.02 0.1" pos="0 0.1 0.12" axisangle="1 0 0 -0.2" condim="1"/>
      <geom name="near_floor" type="capsule" size="0.02 0.08" pos="0 0 0.02" axisangle="1 0 0 1.57" condim="1"/>
    </body>
    <body name="far_basket" pos="0 -1.5 0">
      <geom name="far_wall_back" type="capsule" size="0.02 0.1" pos="0 -0.1 0.12" axisangle="1 0 0 0.2" condim="1"/>
      <geom name="far_wall_front" type="capsule" size="0.02 0.1" pos="0 0.1 0.12" axisangle="1 0 0 -0.2" condim="1"/>
      <geom name="far_floor" type="capsule" size="0.02 0.08" pos="0 0 0.02" axisangle="1 0 0 1.57" condim="1"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="lift" joint="hand_lift"/>
    <motor name="tilt" joint="hand_tilt"/>
  </actuator>
</mujoco>
)MJCF";
  }

  /// d = 4.
  Eigen::Index dim() const noexcept { return 4; }

  /// The compiled model (shared, read-only).
  const mjModel& model() const noexcept { return *model_; }

  /// The names this Tosser found its joints and actuators under.
  const tosser_names& names() const noexcept { return names_; }

  /// Everything that shapes the features, with the sampler: the cache key of a trajectory set.
  /// Records MuJoCo's version and a hash of the model text, so a changed model or simulator
  /// never reuses a cached set, and the names of joints and actuators that differ from dpb's.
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
    // Only names that differ from dpb's, so the built-in models' keys stay as they were.
    const tosser_names ours;
    for (const auto& [role, name, default_name] : named_roles(names_, ours))
      if (name != default_name) p << "; " << role << "=" << name;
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
  tosser(mj_model_ptr model, std::string label, std::uint64_t hash, std::size_t bytes, const char* error,
         tosser_names names)
      : model_label_(std::move(label)), model_hash_(hash), model_bytes_(bytes), names_(std::move(names)) {
    constexpr std::string_view who = "dpb::env::tosser";
    if (!model) {
      std::string text(error);
      while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
      throw dpb::format_error(dpb::detail::message(who, "MuJoCo ", mj_versionString(), " could not load the model (",
                                                   model_label_, "): ", text));
    }
    const mjModel* m = model.get();
    const std::array<const std::string*, 5> joint = {&names_.hand_lift, &names_.hand_tilt, &names_.ball_z,
                                                     &names_.ball_y, &names_.ball_spin};
    std::array<int, 5> joint_id{};
    for (std::size_t j = 0; j < joint_names.size(); ++j) {
      const std::string& name = *joint[j];
      const int id = mj_name2id(m, mjOBJ_JOINT, name.c_str());
      const int wanted = (j == 1 || j == 4) ? mjJNT_HINGE : mjJNT_SLIDE;
      if (id < 0)
        throw dpb::format_error(dpb::detail::message(who, "the model (", model_label_, ") has no joint named ", name,
                                                     role_note(joint_names[j], name)));
      if (m->jnt_type[id] != wanted)
        throw dpb::format_error(dpb::detail::message(who, "joint ", name, role_note(joint_names[j], name),
                                                     " of the model (", model_label_, ") must be a ",
                                                     wanted == mjJNT_HINGE ? "hinge" : "slide"));
      joint_id[j] = id;
      qpos_[j] = m->jnt_qposadr[id];
    }
    // Each actuator must drive its joint directly, so a swapped pair of names is caught here.
    const auto actuator = [&](std::string_view role, const std::string& name, std::size_t j) {
      const int id = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
      if (id < 0)
        throw dpb::format_error(dpb::detail::message(who, "the model (", model_label_, ") has no actuator named ",
                                                     name, role_note(role, name)));
      if (m->actuator_trntype[id] != mjTRN_JOINT || m->actuator_trnid[2 * id] != joint_id[j])
        throw dpb::format_error(dpb::detail::message(who, "actuator ", name, role_note(role, name), " of the model (",
                                                     model_label_, ") must drive joint ", *joint[j],
                                                     role_note(joint_names[j], *joint[j])));
      return id;
    };
    lift_ = actuator("lift", names_.lift, 0);
    tilt_ = actuator("tilt", names_.tilt, 1);
    model_ = std::shared_ptr<const mjModel>(std::move(model));
  }

  /// Each role with its name in `names` and in `other`, in the order of `tosser_names`.
  static std::array<std::tuple<std::string_view, const std::string&, const std::string&>, 7> named_roles(
      const tosser_names& names, const tosser_names& other) {
    return {{{"hand_lift", names.hand_lift, other.hand_lift},
             {"hand_tilt", names.hand_tilt, other.hand_tilt},
             {"ball_z", names.ball_z, other.ball_z},
             {"ball_y", names.ball_y, other.ball_y},
             {"ball_spin", names.ball_spin, other.ball_spin},
             {"lift", names.lift, other.lift},
             {"tilt", names.tilt, other.tilt}}};
  }

  /// " (names.role)" after a name that is not the role's own, so a message says which member of
  /// tosser_names gave it.
  static std::string role_note(std::string_view role, std::string_view name) {
    return name == role ? std::string() : " (names." + std::string(role) + ")";
  }

  /// Refuses an empty name, and two joints or two actuators under one name.
  static void check_names(std::string_view who, const tosser_names& names, std::string_view label) {
    const auto roles = named_roles(names, names);
    for (std::size_t a = 0; a < roles.size(); ++a) {
      const std::string_view role = std::get<0>(roles[a]);
      const std::string& name = std::get<1>(roles[a]);
      if (name.empty()) dpb::detail::fail(who, "names.", role, " is empty (model ", label, ")");
      // Joints are roles 0–4, actuators 5–6: a joint and an actuator may share a name.
      for (std::size_t b = a + 1; b < roles.size(); ++b)
        if ((a < 5) == (b < 5) && std::get<1>(roles[b]) == name)
          dpb::detail::fail(who, "names.", role, " and names.", std::get<0>(roles[b]), " are both \"", name,
                            "\" (model ", label, ")");
    }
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
  tosser_names names_;
  std::array<int, 5> qpos_{};
  int lift_ = -1;
  int tilt_ = -1;
};

static_assert(environment<tosser>);

}  // namespace dpb::env
