#pragma once
// Helpers shared by the Tosser tests (tosser_test.cpp, tosser_published_test.cpp,
// tosser_identity_test.cpp).

#include <dpb/env/tosser.hpp>

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <mujoco/mujoco.h>

#include <array>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace dpb_test {

inline Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v(i++) = x;
  return v;
}

/// The message of the exception of type E that f() throws; fails the test if f throws nothing
/// or something else.
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    FAIL("threw another exception: " << e.what());
  }
  FAIL("threw nothing");
  return {};
}

/// True when `a` and `b` have the same size and the same bytes: stricter than ==, since it also
/// tells −0 from +0 and one NaN from another.
inline bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}

/// True when every recorded vector of `a` has the same bits as that of `b`.
inline bool same_bits(const dpb::env::tosser_rollout& a, const dpb::env::tosser_rollout& b) {
  return same_bits(a.time, b.time) && same_bits(a.ball_y, b.ball_y) && same_bits(a.ball_z, b.ball_z) &&
         same_bits(a.ball_angle, b.ball_angle) && same_bits(a.hand_lift, b.hand_lift) &&
         same_bits(a.hand_tilt, b.hand_tilt);
}

/// The rollout the class comment of dpb::env::tosser describes, written out plainly and apart
/// from tosser::rollout, as the reference for it: a new mjData from mj_makeData, the initial
/// joint positions set by joint name, 1000 calls of mj_step with (lift, tilt) = (c₀, c₁) before
/// steps 150 … 174, (c₂, c₃) before steps 175 … 199 and (0, 0) otherwise, and the time and joint
/// positions read after each step. Inputs are not checked. Safe to call on several threads.
inline dpb::env::tosser_rollout plain_rollout(const dpb::env::tosser& env, const Eigen::VectorXd& initial,
                                              const Eigen::VectorXd& controls) {
  const mjModel* m = &env.model();
  const dpb::env::tosser_names& names = env.names();
  // In the order of the inputs: hand_lift, hand_tilt, ball_z, ball_y, ball_spin.
  const std::array<const std::string*, 5> joints = {&names.hand_lift, &names.hand_tilt, &names.ball_z,
                                                    &names.ball_y, &names.ball_spin};
  std::array<int, 5> qpos{};
  for (std::size_t j = 0; j < joints.size(); ++j)
    qpos[j] = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, joints[j]->c_str())];
  const int lift = mj_name2id(m, mjOBJ_ACTUATOR, names.lift.c_str());
  const int tilt = mj_name2id(m, mjOBJ_ACTUATOR, names.tilt.c_str());

  // Throws rather than REQUIREs: tests call this on several threads, and Catch's assertions are
  // for the main thread only.
  const dpb::env::mj_data_ptr data(mj_makeData(m));
  if (!data) throw std::runtime_error("dpb_test::plain_rollout: mj_makeData failed");
  mjData* d = data.get();
  for (std::size_t j = 0; j < qpos.size(); ++j) d->qpos[qpos[j]] = initial(static_cast<Eigen::Index>(j));
  dpb::env::tosser_rollout r;
  for (Eigen::VectorXd* v : {&r.time, &r.ball_y, &r.ball_z, &r.ball_angle, &r.hand_lift, &r.hand_tilt}) v->resize(1000);
  for (Eigen::Index k = 0; k < 1000; ++k) {
    const bool first = k >= 150 && k < 175, second = k >= 175 && k < 200;
    d->ctrl[lift] = first ? controls(0) : second ? controls(2) : 0.0;
    d->ctrl[tilt] = first ? controls(1) : second ? controls(3) : 0.0;
    mj_step(m, d);
    r.time(k) = d->time;
    r.hand_lift(k) = d->qpos[qpos[0]];
    r.hand_tilt(k) = d->qpos[qpos[1]];
    r.ball_z(k) = d->qpos[qpos[2]];
    r.ball_y(k) = d->qpos[qpos[3]];
    r.ball_angle(k) = d->qpos[qpos[4]];
  }
  return r;
}

}  // namespace dpb_test
