// The 4-DOF ROV model, eqs. (1)-(6) and Table I: kinematics J(psi), Property 1 (M > 0,
// C skew-symmetric, D > 0), restoring forces and the passivity of the unforced plant.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>

#include "rovsmc/rk4.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {
namespace {

constexpr double kPi = std::numbers::pi;

Vec4 random_vec4(std::mt19937& rng, double bound) {
  std::uniform_real_distribution<double> d(-bound, bound);
  return Vec4(d(rng), d(rng), d(rng), d(rng));
}

TEST(Rotation, IsOrthogonalForManyHeadings) {
  for (int k = -400; k <= 400; ++k) {
    const double psi = 0.0173 * k * kPi;  // about -22 rad .. +22 rad
    const Mat4 j = rotation(psi);
    EXPECT_LE((j.transpose() * j - Mat4::Identity()).cwiseAbs().maxCoeff(), 1e-15) << psi;
    EXPECT_LE((j * j.transpose() - Mat4::Identity()).cwiseAbs().maxCoeff(), 1e-15) << psi;
    EXPECT_NEAR(j.determinant(), 1.0, 1e-15) << psi;
  }
}

TEST(Rotation, EntriesOfEquationTwo) {
  const double psi = 0.7;
  const Mat4 j = rotation(psi);
  Mat4 expected;
  // clang-format off
  expected << std::cos(psi), -std::sin(psi), 0, 0,
              std::sin(psi),  std::cos(psi), 0, 0,
              0,              0,             1, 0,
              0,              0,             0, 1;
  // clang-format on
  EXPECT_EQ(j, expected);
  // A quarter turn maps body surge to earth-fixed +y (NED: east).
  const Vec4 earth = rotation(kPi / 2) * Vec4(1.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(earth[0], 0.0, 1e-16);
  EXPECT_NEAR(earth[1], 1.0, 1e-16);
}

TEST(Rotation, RotateAndRotateTransposedEqualTheMatrixProducts) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> heading(-10.0, 10.0);
  for (int k = 0; k < 500; ++k) {
    const double psi = heading(rng);
    const Vec4 v = random_vec4(rng, 5.0);
    const Mat4 j = rotation(psi);
    const double c = std::cos(psi), s = std::sin(psi);
    EXPECT_LE((rotate(c, s, v) - j * v).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((rotate_transposed(c, s, v) - j.transpose() * v).cwiseAbs().maxCoeff(), 1e-14);
    // J^T J v = v.
    EXPECT_LE((rotate_transposed(c, s, rotate(c, s, v)) - v).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Rotation, DerivativeMatchesCentralFiniteDifference) {
  const double h = 1e-6;
  for (int k = -50; k <= 50; ++k) {
    const double psi = 0.13 * k;
    const Mat4 fd = (rotation(psi + h) - rotation(psi - h)) / (2.0 * h);
    // Truncation error h^2/6 ~ 2e-13, rounding ~ 1e-16 / 1e-6 = 1e-10.
    EXPECT_LE((rotation_derivative(psi) - fd).cwiseAbs().maxCoeff(), 1e-9) << psi;
    // dJ/dpsi acts only on the horizontal block.
    EXPECT_EQ(rotation_derivative(psi).bottomRows<2>(), (Eigen::Matrix<double, 2, 4>::Zero()));
    EXPECT_EQ(rotation_derivative(psi).rightCols<2>(), (Eigen::Matrix<double, 4, 2>::Zero()));
  }
}

TEST(Vehicle, InertiaDiagonalIsTableOne) {
  const VehicleModel model;                      // Table I
  EXPECT_NEAR(model.inertia()[0], 8.4, 1e-14);   // m - X_udot = 5.1 + 3.3
  EXPECT_NEAR(model.inertia()[1], 9.4, 1e-14);   // m - Y_vdot = 5.1 + 4.3
  EXPECT_NEAR(model.inertia()[2], 11.5, 1e-14);  // m - Z_wdot = 5.1 + 6.4
  EXPECT_NEAR(model.inertia()[3], 2.7, 1e-14);   // I_z - N_rdot = 0.9 + 1.8
  const Mat4 m = model.inertia_matrix();
  EXPECT_EQ(m, Mat4(model.inertia().asDiagonal()));
}

TEST(Vehicle, DefaultParametersAreTableOne) {
  const VehicleParameters p;
  EXPECT_EQ(p.mass, 5.1);
  EXPECT_EQ(p.weight, 50.0);
  EXPECT_EQ(p.buoyancy, 50.4);
  EXPECT_EQ(p.inertia_z, 0.9);
  EXPECT_EQ(p.added_mass.vec(), Vec4(-3.3, -4.3, -6.4, -1.8));
  EXPECT_EQ(p.linear_damping.vec(), Vec4(-11.2, -13.5, -16.5, -9.6));
  EXPECT_EQ(p.quadratic_damping.vec(), Vec4(-3.2, -2.7, -3.5, -1.3));
}

TEST(Vehicle, RestoringForceOfEquationSix) {
  const VehicleModel model;
  // g = [0, 0, W_B - W, 0] = [0, 0, 0.4, 0] N.
  EXPECT_EQ(model.restoring()[0], 0.0);
  EXPECT_EQ(model.restoring()[1], 0.0);
  EXPECT_NEAR(model.restoring()[2], 0.4, 1e-13);
  EXPECT_EQ(model.restoring()[3], 0.0);
  // Positive buoyancy: the unpowered vehicle at rest accelerates upwards (w_dot < 0, z down).
  const Vec4 accel = model.acceleration(Vec4::Zero(), Vec4::Zero());
  EXPECT_NEAR(accel[2], -0.4 / 11.5, 1e-14);
  EXPECT_EQ(accel[0], 0.0);
  EXPECT_EQ(accel[1], 0.0);
  EXPECT_EQ(accel[3], 0.0);
}

TEST(Vehicle, CoriolisIsSkewSymmetricForArbitraryVelocity) {
  const VehicleModel model;
  std::mt19937 rng(42);
  for (int k = 0; k < 2000; ++k) {
    const Vec4 nu = random_vec4(rng, 3.0);
    const Mat4 c = model.coriolis(nu);
    EXPECT_LE((c + c.transpose()).cwiseAbs().maxCoeff(), 0.0) << nu.transpose();
    EXPECT_LE((model.coriolis_times(nu) - c * nu).cwiseAbs().maxCoeff(),
              1e-14 * (1.0 + (c.cwiseAbs() * nu.cwiseAbs()).maxCoeff()))
        << nu.transpose();
    // nu^T C(nu) nu = 0: the Coriolis and centripetal forces do no work.
    const double work = nu.dot(model.coriolis_times(nu));
    EXPECT_NEAR(work, 0.0, 1e-13) << nu.transpose();
    EXPECT_NEAR(nu.dot(c * nu), 0.0, 1e-13) << nu.transpose();
  }
}

TEST(Vehicle, CoriolisEntriesWithTheErratum) {
  const VehicleModel model;
  const double u = 0.3, v = -0.7;
  const Mat4 c = model.coriolis(Vec4(u, v, 0.2, 0.5));
  const double m1 = 5.1 + 4.3;  // m - Y_vdot
  const double m2 = 5.1 + 3.3;  // m - X_udot
  EXPECT_NEAR(c(0, 3), -m1 * v, 1e-14);
  EXPECT_NEAR(c(1, 3), +m2 * u, 1e-14);  // erratum: the paper prints -M2 u
  EXPECT_NEAR(c(3, 0), m1 * v, 1e-14);
  EXPECT_NEAR(c(3, 1), -m2 * u, 1e-14);
  EXPECT_EQ(c.col(2), Vec4::Zero());
  EXPECT_EQ(c.row(2), Vec4::Zero().transpose());
}

TEST(Vehicle, DampingIsPositiveDefiniteForArbitraryVelocity) {
  const VehicleModel model;
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Vec4 nu = random_vec4(rng, 5.0);
    const Mat4 dm = model.damping_matrix(nu);
    EXPECT_EQ(dm, Mat4(model.damping(nu).asDiagonal()));
    // The smallest possible diagonal entry is the linear term, -N_r = 9.6.
    EXPECT_GE(model.damping(nu).minCoeff(), 9.6 - 1e-12) << nu.transpose();
    const Eigen::LLT<Mat4> llt(dm);
    EXPECT_EQ(llt.info(), Eigen::Success) << nu.transpose();
    const Vec4 x(d(rng), d(rng), d(rng), d(rng));
    EXPECT_GT(x.dot(dm * x), 0.0);
  }
  // Entries by hand: -(X_u + X_u|u| |u|) etc., with |.| (erratum).
  const Vec4 nu(-0.5, 0.2, -1.0, 0.3);
  const Vec4 expected(11.2 + 3.2 * 0.5, 13.5 + 2.7 * 0.2, 16.5 + 3.5 * 1.0, 9.6 + 1.3 * 0.3);
  EXPECT_LE((model.damping(nu) - expected).cwiseAbs().maxCoeff(), 1e-13);
}

TEST(Vehicle, AccelerationSolvesTheBodyFrameEquation) {
  const VehicleModel model;
  std::mt19937 rng(44);
  for (int k = 0; k < 200; ++k) {
    const Vec4 nu = random_vec4(rng, 2.0);
    const Vec4 tau = random_vec4(rng, 10.0);
    const Vec4 nu_dot = model.acceleration(nu, tau);
    // M nu_dot + C(nu) nu + D(nu) nu + g = tau.
    const Vec4 residual = model.inertia_matrix() * nu_dot + model.coriolis(nu) * nu +
                          model.damping_matrix(nu) * nu + model.restoring() - tau;
    EXPECT_LE(residual.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((model.bias_forces(nu) -
               (model.coriolis(nu) * nu + model.damping_matrix(nu) * nu + model.restoring()))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
  }
}

TEST(Vehicle, ScaledMultipliesEveryParameter) {
  VehicleParameters p;
  p.mass = 7.0;
  p.weight = 60.0;
  p.buoyancy = 61.0;
  p.inertia_z = 1.5;
  p.added_mass = {-1.0, -2.0, -3.0, -4.0};
  p.linear_damping = {-5.0, -6.0, -7.0, -8.0};
  p.quadratic_damping = {-9.0, -10.0, -11.0, -12.0};
  for (const double f : {0.8, 1.25, 0.0}) {
    const VehicleParameters q = scaled(p, f);
    EXPECT_EQ(q.mass, p.mass * f);
    EXPECT_EQ(q.weight, p.weight * f);
    EXPECT_EQ(q.buoyancy, p.buoyancy * f);
    EXPECT_EQ(q.inertia_z, p.inertia_z * f);
    EXPECT_EQ(q.added_mass.vec(), p.added_mass.vec() * f);
    EXPECT_EQ(q.linear_damping.vec(), p.linear_damping.vec() * f);
    EXPECT_EQ(q.quadratic_damping.vec(), p.quadratic_damping.vec() * f);
  }
}

TEST(Vehicle, NominalModelIsEightyPercentOfTableOne) {
  const VehicleModel plant;
  const VehicleModel nominal(scaled(VehicleParameters{}, 0.8));
  EXPECT_LE((nominal.inertia() - 0.8 * plant.inertia()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(nominal.restoring()[2], 0.32, 1e-13);
  const Vec4 nu(0.3, -0.2, 0.1, 0.4);
  EXPECT_LE((nominal.damping(nu) - 0.8 * plant.damping(nu)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LE((nominal.coriolis(nu) - 0.8 * plant.coriolis(nu)).cwiseAbs().maxCoeff(), 1e-14);
}

// Passivity (Property 1): with tau = 0, g = 0 and no disturbance, the kinetic energy
// E = 1/2 nu^T M nu obeys E_dot = -nu^T D(nu) nu <= 0 (C does no work).
TEST(Vehicle, UnforcedPlantIsPassive) {
  VehicleParameters p;
  p.buoyancy = p.weight;  // g = 0
  const VehicleModel model(p);
  ASSERT_EQ(model.restoring(), Vec4::Zero());

  // State: nu and the dissipated energy integral of nu^T D nu, to check the energy balance.
  using State = Eigen::Matrix<double, 5, 1>;
  const auto rhs = [&](double, const State& x, State& dx) {
    const Vec4 nu = x.head<4>();
    dx.head<4>() = model.acceleration(nu, Vec4::Zero());
    dx[4] = nu.dot(model.damping(nu).cwiseProduct(nu));
  };
  const auto energy = [&](const State& x) {
    const Vec4 nu = x.head<4>();
    return 0.5 * nu.dot(model.inertia().cwiseProduct(nu));
  };

  std::mt19937 rng(2024);
  for (int trial = 0; trial < 5; ++trial) {
    State x = State::Zero();
    x.head<4>() = random_vec4(rng, 1.5);
    const double e0 = energy(x);
    State k1, k2, k3, k4, scratch;
    const double h = 1e-3;
    double previous = e0;
    for (int k = 0; k < 3000; ++k) {  // 3 s
      rk4_step(rhs, k * h, h, x, k1, k2, k3, k4, scratch);
      const double e = energy(x);
      ASSERT_LE(e, previous) << "kinetic energy increased at step " << k;
      previous = e;
    }
    // The energy lost equals the energy dissipated by D (up to RK4's error).
    EXPECT_NEAR(e0 - energy(x), x[4], 1e-9 * e0);
    // And it has decayed substantially: min D/M ratio is 11.2/8.4 > 1 per second, so
    // E(3) < E(0) e^{-2 * 1.33 * 3}.
    EXPECT_LT(energy(x), e0 * std::exp(-2.0 * (11.2 / 8.4) * 3.0) * 1.0001);
  }
}

}  // namespace
}  // namespace rovsmc
