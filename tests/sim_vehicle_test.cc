// Simulated vehicle (issue 6, sim): tracking a figure-eight at 0.5 m/s within the
// free-flight tolerance, braking within v^2 / (2 a_max) plus the stated margin,
// spring-damper wall contact with force regulation, collision counting against
// the exact geometry, and determinism for a seed.
#include <cmath>

#include <gtest/gtest.h>

#include "asv/core/pose.h"
#include "asv/core/scenario_catalog.h"
#include "asv/executive/control_manager.h"
#include "asv/sim/sim_vehicle.h"

namespace asv::sim {
namespace {

Scenario WallPi() {
  auto sc = ResolveScenario("wall-pi");
  EXPECT_TRUE(sc.ok()) << sc.status().ToString();
  return sc.value();
}

// Figure-eight (Gerono lemniscate) x = A sin(th), y = A/2 sin(2 th) about c,
// with th' ramped smoothly from 0 to w over Tr seconds (quintic smoothstep), so
// the vehicle starts at rest. Peak speed A w sqrt(2).
Reference FigureEight(double t, const Eigen::Vector3d& c, double A, double w, double Tr) {
  double th, thd, thdd;
  if (t < Tr) {
    const double u = t / Tr;
    th = w * Tr * (2.5 * std::pow(u, 4) - 3 * std::pow(u, 5) + std::pow(u, 6));
    thd = w * (10 * u * u * u - 15 * std::pow(u, 4) + 6 * std::pow(u, 5));
    thdd = w / Tr * (30 * u * u - 60 * u * u * u + 30 * std::pow(u, 4));
  } else {
    th = w * Tr * 0.5 + w * (t - Tr);
    thd = w;
    thdd = 0;
  }
  Reference r;
  r.p_W = c + Eigen::Vector3d(A * std::sin(th), 0.5 * A * std::sin(2 * th), 0);
  r.v_W = Eigen::Vector3d(A * std::cos(th) * thd, A * std::cos(2 * th) * thd, 0);
  r.a_W = Eigen::Vector3d(-A * std::sin(th) * thd * thd + A * std::cos(th) * thdd,
                          -2 * A * std::sin(2 * th) * thd * thd + A * std::cos(2 * th) * thdd, 0);
  return r;
}

// Acceptance 2a: a figure-eight at 0.5 m/s (peak) stays within the free-flight
// mode's tracking tolerance (control manager spec, 0.15 m) the whole time,
// with and without seeded wind gusts (0.3 N std per axis, 0.12 m/s^2 on 2.5 kg).
TEST(SimVehicle, FigureEightAtHalfMetrePerSecondWithinFreeFlightTolerance) {
  const Scenario sc = WallPi();
  const double tol = executive::ControlManager().Spec(ControlMode::kFreeFlight).tracking_tolerance_m;
  for (double wind : {0.0, 0.3}) {
    SimOptions opt;
    opt.disturbances.wind_sigma_N = wind;
    opt.disturbances.seed = 11;
    const Eigen::Vector3d c(2.0, 3.0, 1.5);
    SimVehicle sim(&sc, opt, PoseFromYaw(c, 0.0), false);
    ASSERT_TRUE(sim.SetMode(ControlMode::kFreeFlight).ok());
    const double A = 1.0, w = 0.5 / (A * std::sqrt(2.0)), Tr = 5.0;
    const double T_end = Tr + 2 * (2 * M_PI / w);  // two full laps
    double max_err = 0, max_speed = 0;
    for (SimTimeNs t = 0; t < SecondsToNs(T_end); t += 10'000'000) {  // 100 Hz references
      const Reference r = FigureEight(NsToSeconds(t), c, A, w, Tr);
      sim.SendReference(r);
      sim.StepTo(t + 10'000'000);
      const VehicleState s = sim.TrueState();
      max_err = std::max(max_err, (s.T_W_B.translation() - FigureEight(NsToSeconds(s.t), c, A, w, Tr).p_W).norm());
      max_speed = std::max(max_speed, s.v_W.norm());
    }
    EXPECT_LT(max_err, tol) << "wind " << wind;
    EXPECT_GT(max_speed, 0.48) << "the figure-eight must reach 0.5 m/s";
    EXPECT_TRUE(sim.Collisions().empty());
    std::printf("figure-eight 0.5 m/s, wind %.1f N: max tracking error %.4f m (tolerance %.2f m)\n", wind,
                max_err, tol);
  }
}

// Acceptance 2b: a brake from 0.5 m/s stops within v^2 / (2 a_max) plus the
// stated margin: v * (tau_att + step) for the attitude response building up
// the deceleration, plus 0.01 m for the hold at brake_stop_speed.
TEST(SimVehicle, BrakeFromHalfMetrePerSecondStopsWithinBound) {
  const Scenario sc = WallPi();
  SimOptions opt;
  SimVehicle sim(&sc, opt, PoseFromYaw({0.5, 3.0, 1.5}, 0.0), false);
  ASSERT_TRUE(sim.SetMode(ControlMode::kFreeFlight).ok());
  // Accelerate smoothly to 0.5 m/s along +x over 3 s, cruise 3 s.
  for (SimTimeNs t = 0; t < SecondsToNs(6.0); t += 10'000'000) {
    const double ts = NsToSeconds(t), u = std::min(1.0, ts / 3.0);
    Reference r;
    const double s = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    const double dist = ts < 3.0 ? 0.5 * 3.0 * (2.5 * std::pow(u, 4) - 3 * std::pow(u, 5) + std::pow(u, 6))
                                 : 0.75 + 0.5 * (ts - 3.0);
    r.p_W = Eigen::Vector3d(0.5 + dist, 3.0, 1.5);
    r.v_W = Eigen::Vector3d(0.5 * s, 0, 0);
    sim.SendReference(r);
    sim.StepTo(t + 10'000'000);
  }
  const VehicleState at_brake = sim.TrueState();
  const double v0 = at_brake.v_W.norm();
  ASSERT_NEAR(v0, 0.5, 0.02);
  ASSERT_TRUE(sim.SetMode(ControlMode::kBrake).ok());
  sim.StepTo(sim.time() + SecondsToNs(4.0));
  const VehicleState stopped = sim.TrueState();
  EXPECT_LT(stopped.v_W.norm(), 0.005);
  const double d = (stopped.T_W_B.translation() - at_brake.T_W_B.translation()).norm();
  const double a = opt.gains.brake_decel_mps2;
  const double ideal = v0 * v0 / (2 * a);
  const double margin = v0 * (opt.vehicle.tau_att_s + 1e-3) + 0.01;
  std::printf("brake from %.3f m/s: stopped in %.4f m (v^2/2a = %.4f m, bound %.4f m)\n", v0, d, ideal,
              ideal + margin);
  EXPECT_LE(d, ideal + margin);
  EXPECT_GE(d, ideal - 0.01);  // and not by some other means (the bound is tight)
}

// Spring-damper contact with force regulation: pushing on the wall settles at
// the requested force; friction opposes sliding. Tolerance 0.2 N: the force
// integrator removes the steady-state error, residual ripple is below that.
TEST(SimVehicle, DockedContactRegulatesForce) {
  const Scenario sc = WallPi();
  SimOptions opt;
  // Hull front 5 cm from the wall face x = 4.0.
  SimVehicle sim(&sc, opt, PoseFromYaw({4.0 - 0.25 - 0.05, 3.0, 1.2}, 0.0), false);
  ASSERT_FALSE(sim.SetMode(ControlMode::kSlide).ok()) << "slide without contact must be refused";
  ASSERT_TRUE(sim.SetMode(ControlMode::kApproach).ok());
  ASSERT_TRUE(sim.SetMode(ControlMode::kDocked).ok());
  Reference r;
  r.p_W = Eigen::Vector3d(4.0 - 0.25 + 0.03, 3.0, 1.2);
  r.v_W = Eigen::Vector3d(0.0, 0, 0);
  r.contact_force_N = 5.0;
  for (int i = 0; i < 100; ++i) {  // 1 s approach at a slowly moving reference
    Reference ri = r;
    ri.p_W.x() = 4.0 - 0.30 + 0.08 * std::min(1.0, i / 100.0);
    sim.SendReference(ri);
    sim.StepTo(sim.time() + 10'000'000);
  }
  sim.SendReference(r);
  sim.StepTo(sim.time() + SecondsToNs(4.0));
  EXPECT_TRUE(sim.TrueState().in_contact);
  EXPECT_NEAR(sim.ContactNormalForce(), 5.0, 0.2);
  EXPECT_NEAR(sim.ContactNormal().x(), -1.0, 1e-6);
  // Penetration = F / k = 2.5 mm.
  EXPECT_NEAR(sim.TrueState().T_W_B.translation().x(), 4.0 - 0.25 + 5.0 / 2000.0, 1e-3);
  EXPECT_TRUE(sim.Collisions().empty()) << "contact in docked mode is not a collision";
  ASSERT_TRUE(sim.SetMode(ControlMode::kSlide).ok());
}

// Collisions against the exact geometry are counted with time, place and object.
TEST(SimVehicle, FlyingIntoTheWallIsACollision) {
  const Scenario sc = WallPi();
  SimVehicle sim(&sc, SimOptions(), PoseFromYaw({3.4, 3.0, 1.2}, 0.0), false);
  ASSERT_TRUE(sim.SetMode(ControlMode::kFreeFlight).ok());
  Reference r;
  r.p_W = Eigen::Vector3d(4.2, 3.0, 1.2);  // behind the wall face
  sim.SendReference(r);
  sim.StepTo(SecondsToNs(5.0));
  ASSERT_FALSE(sim.Collisions().empty());
  const CollisionEvent& e = sim.Collisions().front();
  EXPECT_EQ(e.object, "wall");
  EXPECT_EQ(e.mode, ControlMode::kFreeFlight);
  EXPECT_NEAR(e.p_W.x(), 4.0, 0.01);  // the hull point that went past the face
  EXPECT_GT(e.t, 0);
  EXPECT_GT(e.speed_mps, 0.1);
  // The wall holds: the hull never gets more than a few cm into it.
  EXPECT_LT(sim.TrueState().T_W_B.translation().x(), 4.0 - 0.25 + 0.03);
}

TEST(SimVehicle, PenetrationAgainstExactShapes) {
  Shape plane;
  plane.type = ShapeType::kPlane;
  plane.center = {4, 0, 1};
  plane.size = {10, 10, 0};
  plane.normal = {-1, 0, 0};
  Eigen::Vector3d n, q;
  const Eigen::Vector3d size(0.5, 0.5, 0.2);
  EXPECT_NEAR(SimVehicle::Penetration(plane, size, {3.8, 0, 1}, 0.0, &n, &q), 0.05, 1e-12);
  EXPECT_NEAR(n.x(), -1.0, 1e-12);
  EXPECT_EQ(SimVehicle::Penetration(plane, size, {3.7, 0, 1}, 0.0, &n, &q), 0.0);
  // Yawed 45 deg: the corner leads, at 0.354 m from the centre.
  EXPECT_NEAR(SimVehicle::Penetration(plane, size, {3.7, 0, 1}, M_PI / 4, &n, &q), 0.25 * std::sqrt(2.0) - 0.3,
              1e-9);
  Shape box;
  box.type = ShapeType::kBox;
  box.center = {0, 0, 0};
  box.size = {1, 1, 1};
  EXPECT_NEAR(SimVehicle::Penetration(box, size, {0, 0, 0.55}, 0.0, &n, &q), 0.05, 1e-9);
  EXPECT_NEAR(n.z(), 1.0, 1e-6);
}

// Same seed, same run; another seed, another run (wind and sensor noise).
TEST(SimVehicle, DeterministicForASeed) {
  const Scenario sc = WallPi();
  auto run = [&](std::uint64_t seed) {
    SimOptions opt;
    opt.disturbances.wind_sigma_N = 1.0;
    opt.disturbances.position_noise_m = 0.01;
    opt.disturbances.seed = seed;
    SimVehicle sim(&sc, opt, PoseFromYaw({2, 3, 1.5}, 0.0), false);
    EXPECT_TRUE(sim.SetMode(ControlMode::kHover).ok());
    sim.StepTo(SecondsToNs(3.0));
    return std::make_pair(Eigen::Vector3d(sim.TrueState().T_W_B.translation()),
                          Eigen::Vector3d(sim.State().T_W_B.translation()));
  };
  const auto a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
  EXPECT_GT((a.first - a.second).norm(), 0.0);  // noise is applied to the measurement
}

}  // namespace
}  // namespace asv::sim
