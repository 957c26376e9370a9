// Tests of env/avoiding.hpp, its scene, its three distance backends and its RRT* planner.

#include <dpb/env/detail/avoiding_planner.hpp>
#include <dpb/env/avoiding.hpp>
#include <dpb/env/avoiding_scene.hpp>
#include <dpb/env/brute_force_distance.hpp>
#include <dpb/env/cgal_distance.hpp>
#include <dpb/env/embree_distance.hpp>
#include <dpb/env/environment.hpp>
#include <dpb/env/trajectory_store.hpp>
#include <dpb/env/triangle_mesh.hpp>

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

using dpb::env::avoiding;
using dpb::env::avoiding_options;
using dpb::env::avoiding_scene;
using dpb::env::brute_force_distance;
using dpb::env::cgal_distance;
using dpb::env::embree_distance;
using dpb::env::triangle_mesh;

static_assert(dpb::env::environment<avoiding>);
static_assert(dpb::env::environment<dpb::env::basic_avoiding<brute_force_distance>>);
static_assert(dpb::env::environment<dpb::env::basic_avoiding<cgal_distance>>);

Eigen::Vector3d uniform_in(std::mt19937_64& rng, const Eigen::AlignedBox3d& box) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) p[k] = box.min()[k] + u(rng) * (box.max()[k] - box.min()[k]);
  return p;
}

/// Distance from p to segment a–b, by projection (clamped).
double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

/// Distance from p to triangle abc by a different route than Ericson's region walk: if p's
/// projection onto the plane has non-negative barycentric coordinates it is the plane distance,
/// otherwise the nearest of the three edges.
double triangle_distance_by_cases(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const Eigen::Vector3d q = p - (p - a).dot(n) / n.squaredNorm() * n;
  const double area = n.norm();
  const double wa = (b - q).cross(c - q).dot(n) / (area * area);
  const double wb = (c - q).cross(a - q).dot(n) / (area * area);
  const double wc = 1.0 - wa - wb;
  if (wa >= 0.0 && wb >= 0.0 && wc >= 0.0) return (p - q).norm();
  return std::min({point_segment_distance(p, a, b), point_segment_distance(p, b, c), point_segment_distance(p, c, a)});
}

/// The whole scene as one mesh and its brute-force distance.
triangle_mesh scene_mesh(const avoiding_scene& s) {
  triangle_mesh m = s.table.mesh;
  m.append(s.laptop.mesh);
  m.append(s.person.mesh);
  return m;
}

/// Points where backends are most likely to disagree: on triangles, and just off them.
std::vector<Eigen::Vector3d> query_points(const triangle_mesh& mesh, std::mt19937_64& rng, int n) {
  std::vector<Eigen::Vector3d> points;
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-1.0, -0.8, -0.3), Eigen::Vector3d(1.0, 1.2, 0.9));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<Eigen::Index> pick(0, mesh.size() - 1);
  std::normal_distribution<double> jitter(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    points.push_back(uniform_in(rng, box));
    const Eigen::Index t = pick(rng);
    double w1 = u(rng), w2 = u(rng);
    if (w1 + w2 > 1.0) {
      w1 = 1.0 - w1;
      w2 = 1.0 - w2;
    }
    const Eigen::Vector3d on = mesh.corner(t, 0) + w1 * (mesh.corner(t, 1) - mesh.corner(t, 0)) +
                               w2 * (mesh.corner(t, 2) - mesh.corner(t, 0));
    points.push_back(on);
    const double scale = std::pow(10.0, -1.0 - 5.0 * u(rng));  // offsets from 0.1 m down to 1e-6 m
    points.push_back(on + scale * Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
  }
  return points;
}

}  // namespace

TEST_CASE("point-triangle distance: Ericson's regions equal the plane-or-edges computation", "[env][avoiding]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d a(g(rng), g(rng), g(rng)), b(g(rng), g(rng), g(rng)), c(g(rng), g(rng), g(rng));
    const Eigen::Vector3d p = 2.0 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const double expected = triangle_distance_by_cases(p, a, b, c);
    const double got = std::sqrt(dpb::env::point_triangle_squared_distance(p, a, b, c));
    INFO("case " << i << " p = " << p.transpose());
    REQUIRE(got == Approx(expected).margin(1e-12).epsilon(1e-12));
  }
  // Hand cases on the unit right triangle (0,0,0), (1,0,0), (0,1,0).
  const Eigen::Vector3d o(0, 0, 0), x(1, 0, 0), y(0, 1, 0);
  CHECK(dpb::env::point_triangle_squared_distance({0.2, 0.2, 3.0}, o, x, y) == Approx(9.0));   // above the face
  CHECK(dpb::env::point_triangle_squared_distance({-1.0, -1.0, 0.0}, o, x, y) == Approx(2.0)); // vertex o
  CHECK(dpb::env::point_triangle_squared_distance({1.0, 1.0, 0.0}, o, x, y) == Approx(0.5));   // edge x–y
}

TEST_CASE("scene meshes: boxes match the analytic box distance, capsules are inscribed", "[env][avoiding]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  const dpb::env::scene_capsule capsule{{0.1, 0.2, 0.3}, {0.4, -0.1, 0.5}, 0.07};
  const triangle_mesh cm = dpb::env::capsule_mesh(capsule, 24, 6);
  CHECK(cm.size() == 4 * 24 * 6);
  for (Eigen::Index v = 0; v < cm.vertices.cols(); ++v)
    REQUIRE(point_segment_distance(cm.vertices.col(v), capsule.a, capsule.b) == Approx(0.07).epsilon(1e-12));
  const triangle_mesh sphere = dpb::env::capsule_mesh({{0, 0, 0}, {0, 0, 0}, 0.1}, 16, 4);
  CHECK(sphere.size() == 4 * 16 * 4 - 2 * 16);
  dpb::env::check_mesh("test", sphere);

  // Outside a tessellated capsule the mesh distance lies between the true distance and the true
  // distance plus the sagitta r(1 − cos(π/24)) of the faces (the mesh is inside the capsule).
  const brute_force_distance capsule_distance(cm);
  const double sagitta = 0.07 * (1.0 - std::cos(std::numbers::pi / 24)) * 2.0;  // rings and segments
  const Eigen::AlignedBox3d around(Eigen::Vector3d(-0.2, -0.4, 0.0), Eigen::Vector3d(0.7, 0.5, 0.8));
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = uniform_in(rng, around);
    const double exact = point_segment_distance(p, capsule.a, capsule.b) - capsule.radius;
    if (exact <= 0.0) continue;
    const double mesh = capsule_distance.distance(p);
    REQUIRE(mesh >= exact - 1e-12);
    REQUIRE(mesh <= exact + sagitta);
  }

  // A rotated box: outside, the mesh distance is the analytic ‖max(|local| − half, 0)‖.
  dpb::env::scene_box box;
  box.centre = {0.1, -0.2, 0.3};
  box.axes = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  box.half = {0.2, 0.05, 0.1};
  const brute_force_distance box_distance(dpb::env::box_mesh(box));
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p = uniform_in(rng, around);
    const Eigen::Vector3d local = box.axes.transpose() * (p - box.centre);
    const Eigen::Vector3d outside = (local.cwiseAbs() - box.half).cwiseMax(0.0);
    if (box.contains(p)) continue;
    REQUIRE(box_distance.distance(p) == Approx(outside.norm()).margin(1e-12));
  }
}

TEST_CASE("distance backends: brute force, CGAL and Embree agree to 1e-9", "[env][avoiding][backends]") {
  std::mt19937_64 rng{Catch::rngSeed()};
  const avoiding_scene scene = avoiding_scene::standard();
  for (const triangle_mesh* mesh :
       std::vector<const triangle_mesh*>{&scene.table.mesh, &scene.laptop.mesh, &scene.person.mesh, nullptr}) {
    const triangle_mesh m = mesh != nullptr ? *mesh : scene_mesh(scene);
    const brute_force_distance reference(m);
    const cgal_distance cgal(m);
    const embree_distance embree(m);
    std::uniform_real_distribution<double> cap(0.0, 0.3);
    double worst_cgal = 0.0, worst_embree = 0.0;
    for (const Eigen::Vector3d& p : query_points(m, rng, 700)) {
      const auto expected = reference.nearest(p);
      const auto c = cgal.nearest(p);
      const auto e = embree.nearest(p);
      INFO("mesh of " << m.size() << " triangles, p = " << p.transpose() << ", brute force " << expected.distance);
      REQUIRE(std::abs(c.distance - expected.distance) <= 1e-9);
      REQUIRE(std::abs(e.distance - expected.distance) <= 1e-9);
      // The reported triangle is at the reported distance.
      REQUIRE(std::abs(std::sqrt(dpb::env::point_triangle_squared_distance(p, m, c.triangle)) - c.distance) <= 1e-12);
      REQUIRE(std::abs(std::sqrt(dpb::env::point_triangle_squared_distance(p, m, e.triangle)) - e.distance) <= 1e-12);
      CHECK(cgal.distance(p) == c.distance);
      CHECK(embree.distance(p) == e.distance);
      const double r = cap(rng);
      const double clamped = std::min(expected.distance, r);
      REQUIRE(std::abs(reference.clamped_distance(p, r) - clamped) <= 1e-9);
      REQUIRE(std::abs(cgal.clamped_distance(p, r) - clamped) <= 1e-9);
      REQUIRE(std::abs(embree.clamped_distance(p, r) - clamped) <= 1e-9);
      worst_cgal = std::max(worst_cgal, std::abs(c.distance - expected.distance));
      worst_embree = std::max(worst_embree, std::abs(e.distance - expected.distance));
    }
    CAPTURE(m.size(), worst_cgal, worst_embree);
    CHECK(worst_embree <= 1e-9);
  }
}

TEST_CASE("distance backends: copies share their index and answer from several threads", "[env][avoiding][backends]") {
  const avoiding_scene scene = avoiding_scene::standard();
  const embree_distance embree(scene.person.mesh);
  const cgal_distance cgal(scene.person.mesh);
  const brute_force_distance reference(scene.person.mesh);
  std::mt19937_64 rng{Catch::rngSeed()};
  const auto points = query_points(scene.person.mesh, rng, 200);
  std::vector<double> serial;
  for (const auto& p : points) serial.push_back(reference.distance(p));
  std::vector<double> from_embree(points.size()), from_cgal(points.size());
  const embree_distance embree_copy = embree;
  const cgal_distance cgal_copy = cgal;
  std::thread t1([&] {
    for (std::size_t i = 0; i < points.size(); ++i) from_embree[i] = embree_copy.distance(points[i]);
  });
  std::thread t2([&] {
    for (std::size_t i = 0; i < points.size(); ++i) from_cgal[i] = cgal_copy.distance(points[i]);
  });
  t1.join();
  t2.join();
  for (std::size_t i = 0; i < points.size(); ++i) {
    REQUIRE(std::abs(from_embree[i] - serial[i]) <= 1e-9);
    REQUIRE(std::abs(from_cgal[i] - serial[i]) <= 1e-9);
  }
}

TEST_CASE("segment_clear: sphere tracing accepts clear segments and rejects touching ones", "[env][avoiding]") {
  // One obstacle: a ball of radius 0.1 at the origin; clearance = |p| − 0.1.
  const auto ball = [](const Eigen::Vector3d& p) { return p.norm() - 0.1; };
  const dpb::detail::clearance_ref clearance(ball);
  const double margin = 0.03, tolerance = 0.002;
  std::mt19937_64 rng{Catch::rngSeed()};
  const Eigen::AlignedBox3d box(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5));
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d a = uniform_in(rng, box), b = uniform_in(rng, box);
    if (ball(a) < margin + tolerance || ball(b) < margin + tolerance) continue;
    const double exact = point_segment_distance(Eigen::Vector3d::Zero(), a, b) - 0.1;  // the segment's clearance
    const bool clear = dpb::detail::segment_clear(clearance, a, b, margin, tolerance);
    INFO("a = " << a.transpose() << " b = " << b.transpose() << " clearance " << exact);
    if (exact < margin) REQUIRE_FALSE(clear);           // never accepts a segment that comes too close
    if (exact >= margin + tolerance) REQUIRE(clear);    // the trace's samples all see ≥ margin + tolerance
    (clear ? accepted : rejected) += 1;
  }
  CAPTURE(accepted, rejected);
  CHECK(accepted > 100);
  CHECK(rejected > 100);
}

TEST_CASE("rrt_star: a path around a wall, deterministic in its seed, none when the goal is walled in",
          "[env][avoiding][planner]") {
  // A wall x ∈ [−0.05, 0.05], y ∈ [−1, 0.6], z ∈ [0, 1]; clearance by the box distance.
  const dpb::env::scene_box wall{{0.0, -0.2, 0.5}, Eigen::Matrix3d::Identity(), {0.05, 0.8, 0.5}};
  const auto wall_clearance = [&](const Eigen::Vector3d& p) {
    return ((p - wall.centre).cwiseAbs() - wall.half).cwiseMax(0.0).norm();
  };
  dpb::detail::rrt_star_problem problem;
  problem.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1));
  problem.start = {-0.5, 0.0, 0.5};
  problem.goal = {0.5, 0.0, 0.5};
  problem.margin = 0.03;
  problem.tolerance = 0.002;
  problem.range = 0.25;
  problem.iterations = 1500;
  const dpb::detail::clearance_ref clearance(wall_clearance);
  const Eigen::Matrix3Xd path = dpb::detail::rrt_star(problem, clearance, 42);
  REQUIRE(path.cols() >= 3);  // it must go around the wall's free end at y > 0.6
  CHECK(path.col(0) == problem.start);
  CHECK(path.col(path.cols() - 1) == problem.goal);
  double length = 0.0;
  for (Eigen::Index i = 0; i + 1 < path.cols(); ++i) {
    REQUIRE(dpb::detail::segment_clear(clearance, path.col(i), path.col(i + 1), problem.margin, problem.tolerance));
    length += (path.col(i + 1) - path.col(i)).norm();
  }
  // The path crosses x = 0 at y ≥ 0.6 + margin, so it is at least 2·√(0.5² + 0.63²) long.
  CHECK(length >= 2.0 * std::hypot(0.5, 0.6 + 0.03));
  CHECK(path.row(1).maxCoeff() >= 0.6 + 0.03);

  const Eigen::Matrix3Xd again = dpb::detail::rrt_star(problem, clearance, 42);
  CHECK(again == path);
  const Eigen::Matrix3Xd other = dpb::detail::rrt_star(problem, clearance, 43);
  REQUIRE(other.cols() >= 2);
  CHECK(!(other.cols() == path.cols() && other == path));

  // The goal enclosed by a shell: clearance to a sphere of radius 0.2 around the goal.
  const auto shell = [&](const Eigen::Vector3d& p) { return std::abs((p - problem.goal).norm() - 0.2); };
  problem.iterations = 200;
  CHECK(dpb::detail::rrt_star(problem, dpb::detail::clearance_ref(shell), 1).cols() == 0);
}

TEST_CASE("avoiding: models the environment concept, parameters name everything", "[env][avoiding]") {
  const avoiding env;
  CHECK(avoiding::name == "avoiding");
  CHECK(env.dim() == 4);
  const std::string p = env.parameters();
  CHECK(p.find("backend=embree") != std::string::npos);
  CHECK(p.find("iterations=150") != std::string::npos);
  avoiding_options o;
  o.iterations = 151;
  CHECK(avoiding(o).parameters() != p);
  avoiding_scene s = avoiding_scene::standard();
  s.person.mesh.vertices(0, 0) += 1e-9;
  CHECK(avoiding({}, s).parameters() != p);
  CHECK(dpb::env::basic_avoiding<brute_force_distance>().parameters() != p);
}

TEST_CASE("avoiding: planned paths start and end at the fixed poses and are collision-free",
          "[env][avoiding][planner]") {
  const avoiding env;
  const avoiding_scene& scene = env.scene();
  const brute_force_distance table(scene.table.mesh), laptop(scene.laptop.mesh), person(scene.person.mesh);
  const auto clearance = [&](const Eigen::Vector3d& p) {
    return std::min({table.distance(p), laptop.distance(p), person.distance(p)});
  };
  const Eigen::Index w = env.options().waypoints;
  const std::uint64_t base = Catch::rngSeed();
  double closest = 1e9;
  for (std::uint64_t i = 0; i < 30; ++i) {
    const auto path = env.plan(base * 1000 + i);
    INFO("item seed " << base * 1000 + i << ", midpoint " << path.midpoint.transpose());
    REQUIRE(path.waypoints.cols() == w);
    REQUIRE(path.waypoints.col(0) == scene.start);
    REQUIRE(path.waypoints.col(w - 1) == scene.target);
    REQUIRE(scene.midpoint_box.contains(path.midpoint));
    // The midpoint and every polyline vertex are waypoints, in order.
    Eigen::Index next = 0;
    for (Eigen::Index v = 0; v < path.vertices.cols(); ++v) {
      while (next < w && path.waypoints.col(next) != path.vertices.col(v)) ++next;
      REQUIRE(next < w);
    }
    CHECK((path.vertices.colwise() - path.midpoint).colwise().norm().minCoeff() == 0.0);
    // Densely along every waypoint segment (1 mm steps), brute force: clearance ≥ margin, in no solid.
    for (Eigen::Index k = 0; k + 1 < w; ++k) {
      const Eigen::Vector3d a = path.waypoints.col(k), b = path.waypoints.col(k + 1);
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.001)));
      for (int s = 0; s <= steps; ++s) {
        const Eigen::Vector3d q = a + (static_cast<double>(s) / steps) * (b - a);
        const double c = clearance(q);
        closest = std::min(closest, c);
        INFO("segment " << k << " point " << q.transpose() << " clearance " << c);
        REQUIRE(c >= scene.margin - 1e-12);
        REQUIRE_FALSE(scene.inside_obstacle(q));
        REQUIRE(scene.workspace.contains(q));
      }
    }
  }
  CAPTURE(closest);
  CHECK(closest >= scene.margin);
}

TEST_CASE("avoiding: features equal a brute-force recomputation from the waypoints", "[env][avoiding]") {
  const avoiding env;
  const avoiding_scene& scene = env.scene();
  const brute_force_distance laptop(scene.laptop.mesh), person(scene.person.mesh);
  const Eigen::Vector4d scale = env.options().scale;
  for (std::uint64_t i = 0; i < 20; ++i) {
    const std::uint64_t seed = Catch::rngSeed() + 7 * i;
    const auto path = env.plan(seed);
    const Eigen::Matrix3Xd& w = path.waypoints;
    double height = 0.0, length = 0.0, near_laptop = 1e9, near_person = 1e9;
    for (Eigen::Index k = 0; k < w.cols(); ++k) {
      height += w(2, k) - scene.table_top;
      near_laptop = std::min(near_laptop, laptop.distance(w.col(k)));
      near_person = std::min(near_person, person.distance(w.col(k)));
      if (k > 0) length += (w.col(k) - w.col(k - 1)).norm();
    }
    const Eigen::Vector4d expected(height / static_cast<double>(w.cols()) / scale[0], near_laptop / scale[1],
                                   length / scale[2], near_person / scale[3]);
    const Eigen::VectorXd phi = env.sample_features(seed);
    INFO("item seed " << seed << " phi " << phi.transpose() << " expected " << expected.transpose());
    REQUIRE(phi.size() == 4);
    REQUIRE((phi - expected).cwiseAbs().maxCoeff() <= 1e-9);
    // Physical bounds: every distance is at least the margin, the path at least the straight line.
    CHECK(phi[1] * scale[1] >= scene.margin);
    CHECK(phi[3] * scale[3] >= scene.margin);
    CHECK(phi[2] * scale[2] >= (scene.target - scene.start).norm() - 1e-12);
    CHECK(phi[0] * scale[0] >= scene.margin);
  }
}

TEST_CASE("avoiding: the same item seed gives the same path, also from several threads at once",
          "[env][avoiding][planner]") {
  const avoiding env;
  const std::uint64_t base = Catch::rngSeed();
  const int n = 12;
  std::vector<Eigen::Matrix3Xd> serial;
  for (int i = 0; i < n; ++i) serial.push_back(env.plan(base + static_cast<std::uint64_t>(i)).waypoints);
  CHECK(serial[0] != serial[1]);
  const avoiding twin;  // a separately built environment
  CHECK(twin.plan(base).waypoints == serial[0]);
  // Two threads planning interleaved items at the same time: OMPL's RNG seeding must not race.
  std::vector<Eigen::Matrix3Xd> parallel(static_cast<std::size_t>(n));
  const auto work = [&](int first) {
    for (int i = first; i < n; i += 2)
      parallel[static_cast<std::size_t>(i)] = env.plan(base + static_cast<std::uint64_t>(i)).waypoints;
  };
  std::thread t0(work, 0), t1(work, 1);
  t0.join();
  t1.join();
  for (int i = 0; i < n; ++i) {
    INFO("item " << i);
    CHECK(parallel[static_cast<std::size_t>(i)] == serial[static_cast<std::size_t>(i)]);
  }
}

TEST_CASE("avoiding: a trajectory set is the same on one thread and on two", "[env][avoiding][planner]") {
  const avoiding env;
  const std::uint64_t seed = Catch::rngSeed();
  const Eigen::MatrixXd one = dpb::env::generate_trajectory_features(env, 16, seed, 1, false);
  const Eigen::MatrixXd two = dpb::env::generate_trajectory_features(env, 16, seed, 2, false);
  CHECK(one == two);
  CHECK(one.col(5) == env.sample_features(dpb::env::item_seed(seed, 5)));
}

TEST_CASE("avoiding: the three backends plan the same paths", "[env][avoiding][planner][backends]") {
  const avoiding embree_env;
  const dpb::env::basic_avoiding<cgal_distance> cgal_env;
  const dpb::env::basic_avoiding<brute_force_distance> reference_env;
  for (std::uint64_t seed : {Catch::rngSeed(), Catch::rngSeed() + 1}) {
    const auto expected = reference_env.plan(seed).waypoints;
    INFO("item seed " << seed);
    const auto e = embree_env.plan(seed).waypoints;
    const auto c = cgal_env.plan(seed).waypoints;
    REQUIRE(e.cols() == expected.cols());
    REQUIRE(c.cols() == expected.cols());
    CHECK((e - expected).cwiseAbs().maxCoeff() <= 1e-9);
    CHECK((c - expected).cwiseAbs().maxCoeff() <= 1e-9);
  }
}

TEST_CASE("avoiding: bad input is rejected with the argument's name", "[env][avoiding][errors]") {
  using Catch::Matchers::Contains;
  const auto with = [](auto change) {
    avoiding_options o;
    change(o);
    return o;
  };
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.iterations = 0; })), Contains("options.iterations"));
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.range = -1.0; })), Contains("options.range = -1"));
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.goal_bias = 1.0; })), Contains("options.goal_bias"));
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.tolerance = 0.0; })), Contains("options.tolerance"));
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.waypoints = 1; })), Contains("options.waypoints = 1"));
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.max_midpoints = 0; })), Contains("options.max_midpoints"));
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.scale[2] = std::nan(""); })), Contains("options.scale[2]"));
  CHECK_THROWS_WITH(avoiding(with([](auto& o) { o.clearance_cap = 0.01; })), Contains("options.clearance_cap"));
  CHECK_THROWS_AS(avoiding(with([](auto& o) { o.iterations = 0; })), dpb::invalid_argument);

  avoiding_scene s = avoiding_scene::standard();
  s.start = {0.0, 0.05, 0.01};  // inside the laptop's base
  CHECK_THROWS_WITH(avoiding({}, s), Contains("scene.start"));
  s = avoiding_scene::standard();
  s.target = {2.0, 0.0, 0.1};
  CHECK_THROWS_WITH(avoiding({}, s), Contains("scene.target"));
  s = avoiding_scene::standard();
  s.margin = 0.0;
  CHECK_THROWS_WITH(avoiding({}, s), Contains("scene.margin"));
  s = avoiding_scene::standard();
  s.midpoint_box.max().x() = 2.0;
  CHECK_THROWS_WITH(avoiding({}, s), Contains("scene.midpoint_box"));
  s = avoiding_scene::standard();
  s.person.mesh.triangles(1, 3) = 1000000;
  CHECK_THROWS_WITH(avoiding({}, s), Contains("mesh.triangles(1, 3) = 1000000"));

  triangle_mesh degenerate;
  degenerate.vertices.resize(3, 3);
  degenerate.vertices << 0, 1, 2, 0, 1, 2, 0, 1, 2;  // collinear
  degenerate.triangles.resize(3, 1);
  degenerate.triangles << 0, 1, 2;
  CHECK_THROWS_WITH(brute_force_distance(degenerate), Contains("degenerate"));
  CHECK_THROWS_WITH(cgal_distance(triangle_mesh{}), Contains("dpb::env::cgal_distance: mesh has no triangles"));
  CHECK_THROWS_WITH(embree_distance(triangle_mesh{}), Contains("dpb::env::embree_distance: mesh has no triangles"));
  CHECK_THROWS_WITH(dpb::env::capsule_mesh({{0, 0, 0}, {1, 0, 0}, 0.1}, 2), Contains("segments = 2"));

  const avoiding env;
  CHECK_THROWS_WITH(env.features(Eigen::Matrix3Xd::Zero(3, 1)), Contains("waypoints has 1 columns"));
  Eigen::Matrix3Xd bad = Eigen::Matrix3Xd::Zero(3, 4);
  bad(1, 2) = std::nan("");
  CHECK_THROWS_WITH(env.features(bad), Contains("waypoints(1, 2)"));
}
