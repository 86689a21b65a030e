// The ocean current (current.hpp) and the plant in it (VehicleModel::acceleration_in_current):
// physics checks against analytic values from the vehicle's own parameters, the Gauss-Markov
// process's statistics, determinism, and the scenario keys.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "rovsmc/csv_log.hpp"
#include "rovsmc/current.hpp"
#include "rovsmc/plant.hpp"
#include "rovsmc/scenario.hpp"
#include "rovsmc/simulation.hpp"
#include "rovsmc/study.hpp"
#include "same_bits.hpp"

namespace rovsmc {
namespace {

// --- The Gauss-Markov process.

CurrentParameters one_axis(double time_constant, double std, double horizon,
                           std::uint64_t seed = 7) {
  CurrentParameters p;
  p.gauss_markov.x = {time_constant, std, seed, 100.0 * std};  // the limit far: no clamp
  p.gauss_markov.sample_period = 0.1;
  p.horizon = horizon;
  return p;
}

TEST(OceanCurrent, NoneByDefault) {
  const OceanCurrent c;
  EXPECT_FALSE(c.enabled());
  EXPECT_TRUE(c.knots().empty());
  const CurrentSample s = c.at(12.3);
  EXPECT_EQ(s.velocity, Vec3::Zero());
  EXPECT_EQ(s.rate, Vec3::Zero());
}

TEST(OceanCurrent, ConstantPartFlowsTowardsTheDirectionInNed) {
  CurrentParameters p;
  p.speed = 0.5;
  p.direction = std::numbers::pi / 2;  // towards east
  p.vertical = 0.1;                    // downwards
  const OceanCurrent c(p);
  ASSERT_TRUE(c.enabled());
  const CurrentSample s = c.at(3.0);
  EXPECT_NEAR(s.velocity[0], 0.0, 1e-16);
  EXPECT_DOUBLE_EQ(s.velocity[1], 0.5);
  EXPECT_DOUBLE_EQ(s.velocity[2], 0.1);
  EXPECT_EQ(s.rate, Vec3::Zero());
}

// Over 10^6 knots (T = 1 s, Delta = 0.1 s: a = exp(-0.1)) the sample standard deviation, the
// mean and the autocorrelation at lags T and 2 T. Their sampling errors for an AR(1) of N
// samples: the variance's relative std is sqrt(2 (1 + a^2) / ((1 - a^2) N)) = 0.0045, so the
// std's is 0.0022 (tolerance 1.5 %, ~7 sigma); the mean's std is sigma sqrt((1 + a) / ((1 - a)
// N)) = 0.0045 sigma (tolerance 0.03 sigma); an autocorrelation's is about
// sqrt((1 + a^2) / ((1 - a^2) N)) = 0.0032 (tolerance 0.02).
TEST(OceanCurrent, GaussMarkovHasItsStdAndAutocorrelation) {
  const double sigma = 0.2, time_constant = 1.0;
  const OceanCurrent c(one_axis(time_constant, sigma, 1e5));
  const std::vector<Vec3>& x = c.knots();
  ASSERT_EQ(x.size(), 1000002u);
  const auto n = static_cast<double>(x.size());
  double mean = 0.0;
  for (const Vec3& k : x) mean += k[0];
  mean /= n;
  double variance = 0.0;
  for (const Vec3& k : x) variance += (k[0] - mean) * (k[0] - mean);
  variance /= n;
  EXPECT_NEAR(mean, 0.0, 0.03 * sigma);
  EXPECT_NEAR(std::sqrt(variance), sigma, 0.015 * sigma);
  for (const int lag : {10, 20}) {  // tau = T, 2 T
    double sum = 0.0;
    for (std::size_t k = 0; k + static_cast<std::size_t>(lag) < x.size(); ++k) {
      sum += (x[k][0] - mean) * (x[k + static_cast<std::size_t>(lag)][0] - mean);
    }
    const double rho = sum / (n - lag) / variance;
    EXPECT_NEAR(rho, std::exp(-lag * 0.1 / time_constant), 0.02) << "lag " << lag;
  }
  // The other axes have std 0: nothing.
  for (const Vec3& k : x) {
    ASSERT_EQ(k[1], 0.0);
    ASSERT_EQ(k[2], 0.0);
  }
}

TEST(OceanCurrent, SameSeedSameBitsOtherSeedOtherNumbers) {
  const OceanCurrent a(one_axis(5.0, 0.1, 100.0, 11));
  const OceanCurrent b(one_axis(5.0, 0.1, 100.0, 11));
  const OceanCurrent c(one_axis(5.0, 0.1, 100.0, 12));
  ASSERT_EQ(a.knots().size(), 1002u);
  int differ = 0;
  for (std::size_t k = 0; k < a.knots().size(); ++k) {
    ASSERT_TRUE(test::same(a.knots()[k], b.knots()[k])) << k;
    if (a.knots()[k][0] != c.knots()[k][0]) ++differ;
  }
  EXPECT_EQ(differ, 1002);
}

TEST(OceanCurrent, LimitClampsEveryKnot) {
  CurrentParameters p = one_axis(2.0, 1.0, 1000.0);
  p.gauss_markov.x.limit = 0.5;
  const OceanCurrent c(p);
  int at_limit = 0;
  for (const Vec3& k : c.knots()) {
    ASSERT_LE(std::abs(k[0]), 0.5);
    if (std::abs(k[0]) == 0.5) ++at_limit;
  }
  EXPECT_GT(at_limit, 1000);  // |x| > sigma / 2 about 62 % of the time
}

TEST(OceanCurrent, InterpolatesLinearlyWithTheSlopeAsRateAndHoldsAfterTheHorizon) {
  CurrentParameters p = one_axis(5.0, 0.1, 10.0);
  p.speed = 0.3;  // towards north
  const OceanCurrent c(p);
  const std::vector<Vec3>& x = c.knots();
  ASSERT_EQ(x.size(), 102u);
  const CurrentSample s = c.at(2.025);  // a quarter of the way from knot 20 to knot 21
  EXPECT_NEAR(s.velocity[0], 0.3 + x[20][0] + 0.25 * (x[21][0] - x[20][0]), 1e-15);
  EXPECT_NEAR(s.rate[0], (x[21][0] - x[20][0]) / 0.1, 1e-12);
  EXPECT_EQ(c.at(2.0).velocity[0], 0.3 + x[20][0]);  // on a knot: the knot
  const CurrentSample after = c.at(50.0);
  EXPECT_EQ(after.velocity[0], 0.3 + x.back()[0]);
  EXPECT_EQ(after.rate, Vec3::Zero());
}

TEST(OceanCurrent, RefusesValuesOutOfRangeNamingTheField) {
  const auto message = [](const CurrentParameters& p) -> std::string {
    try {
      OceanCurrent c(p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  CurrentParameters p;
  p.speed = -1.0;
  EXPECT_EQ(message(p), "current.speed = -1 is out of range (allowed: speed >= 0 [m/s])");
  p = one_axis(0.0, 0.1, 10.0);
  EXPECT_EQ(message(p),
            "current.gauss_markov.x.time_constant = 0 is out of range (allowed: time_constant > "
            "0 [s])");
  p = one_axis(1.0, 0.1, 1e7);
  p.gauss_markov.sample_period = 0.1;
  EXPECT_NE(message(p).find("current.gauss_markov.sample_period"), std::string::npos);
}

// --- The plant in a current.

// C_RB(nu) nu + C_A(nu_r) nu_r at nu_r = nu is eq. (4)'s C(nu) nu: with no current the split
// model is the paper's, to rounding (the products are grouped differently, so not bit for bit).
TEST(PlantInCurrent, SplitCoriolisIsThePapersAtNoCurrent) {
  const VehicleModel model;
  const Vec4 nu(0.3, -0.2, 0.1, 0.4);
  const Vec4 tau(1.0, -2.0, 0.5, 0.3);
  const Vec4 split = model.acceleration_in_current(nu, nu, Vec4::Zero(), tau);
  const Vec4 paper = model.acceleration(nu, tau);
  for (int i = 0; i < kDof; ++i) EXPECT_NEAR(split[i], paper[i], 1e-14) << i;
}

CurrentParameters constant_current(double speed, double direction, double vertical) {
  CurrentParameters c;
  c.speed = speed;
  c.direction = direction;
  c.vertical = vertical;
  return c;
}

// J(psi) nu after 60 s with zero thrust from rest at `eta` (RK4 step 1 ms).
Vec4 unpowered_earth_velocity(const ClosedLoopParameters& loop, const Vec4& eta) {
  InitialConditions initial;
  initial.eta = eta;
  initial.nu = Vec4::Zero();
  Plant plant(loop, initial, 0.001);
  plant.steps(ThrustVector::Zero(), 60000);
  const ClosedLoopState& x = plant.state();
  return rotation(x.eta()[3]) * x.nu();
}

// With no control (zero thrust) in a constant current, the water drags the vehicle along until
// it moves with it: the steady earth-fixed velocity J(psi) nu is V_c. Neutrally buoyant (W_B =
// W) so that the heave axis has no restoring force and the vertical current is met too. The
// slowest time constant (M/D: surge (5.1 + 3.3) / 11.2 = 0.75 s) makes 60 s about 80 of them.
TEST(PlantInCurrent, UnpoweredVehicleDriftsWithTheCurrent) {
  ClosedLoopParameters loop;
  loop.plant.buoyancy = loop.plant.weight;
  loop.disturbance = SineParameters{};
  loop.current = constant_current(0.3, 0.7, 0.05);
  const Vec4 earth = unpowered_earth_velocity(loop, Vec4(1.0, -2.0, 3.0, 0.4));
  const Vec3 v_c = OceanCurrent(loop.current).constant();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(earth[i], v_c[i], 1e-6) << i;
  EXPECT_NEAR(earth[3], 0.0, 1e-6);  // no yaw rate
}

// The paper's vehicle is 0.4 N buoyant: horizontally it drifts with the current; vertically it
// rises relative to the water at the terminal velocity w_r where the damping balances the
// buoyancy, -(Z_w + Z_ww |w_r|) w_r = -(W_B - W) (the heave row of D(nu_r) nu_r + g = 0).
TEST(PlantInCurrent, BuoyantVehicleRisesThroughTheCurrentAtItsTerminalVelocity) {
  ClosedLoopParameters loop;
  loop.disturbance = SineParameters{};
  loop.current = constant_current(0.2, -2.0, 0.05);
  const Vec4 earth = unpowered_earth_velocity(loop, Vec4::Zero());
  const Vec3 v_c = OceanCurrent(loop.current).constant();
  EXPECT_NEAR(earth[0], v_c[0], 1e-6);
  EXPECT_NEAR(earth[1], v_c[1], 1e-6);
  // w_r < 0 (up), |w_r| = -w_r: (-Z_w + Z_ww w_r) w_r = -g_z, i.e. a w_r^2 + b w_r + g_z = 0
  // with a = Z_ww < 0, b = -Z_w > 0; the negative root.
  const VehicleParameters& p = loop.plant;
  const double g_z = p.buoyancy - p.weight;
  const double a = p.quadratic_damping.heave, b = -p.linear_damping.heave;
  const double w_r = (-b + std::sqrt(b * b - 4.0 * a * g_z)) / (2.0 * a);
  ASSERT_LT(w_r, 0.0);
  EXPECT_NEAR(earth[2], v_c[2] + w_r, 1e-6);
}

// Holding position against a constant current: at rest (nu = 0) the water flows past at
// nu_r = -nu_c, and the thrusters' body force B f must balance C_A(nu_r) nu_r + D(nu_r) nu_r + g
// (the Munk moment, the damping at the current's speed, the buoyancy). The controller (ANTSMC,
// the paper's, with a boundary layer so that the switching does not chatter the thrust, whose
// mean would then carry the damping's curvature times the chattering velocity's variance) holds
// eta_d = 0; the mean of B f over the last 20 s of 80 s is compared with the value from the
// vehicle's own parameters. Measured: the mean velocity is below 6e-7 m/s on every DOF and the
// mean force is off by at most 2.5e-4 N (1e-4 of |tau| = 2.45 N; the yaw row, the Munk moment
// of 0.017 N m, is off by 1.5 % of itself): the size the damping's curvature gives a residual
// velocity fluctuation of a few mm/s (X_u|u| sigma_u^2 = 1.4e-4 N at sigma_u = 7 mm/s; the
// fluctuation itself is not measured here). Tolerance: 5e-4 of
// |tau| on every row (a missing term, e.g. damping on nu instead of nu_r, is the whole force)
// and 1e-5 m/s on the mean velocity.
TEST(PlantInCurrent, HoldingPositionTheThrustBalancesTheDampingAtTheCurrentsSpeed) {
  Scenario s = default_scenario();
  s.loop.reference = SineParameters{};  // hold eta_d = 0
  s.loop.disturbance = SineParameters{};
  s.loop.current = constant_current(0.2, 0.5, 0.03);
  NamedController antsmc = *s.find("antsmc");
  antsmc.parameters.law.boundary_layer.setConstant(0.05);
  s.simulation.duration = 80.0;
  s.simulation.step = 0.001;
  s.simulation.log_interval = 0.001;
  const ClosedLoopParameters parameters = s.loop_for(antsmc);
  const ClosedLoop loop(parameters);

  struct Mean final : LogSink {
    const Thrusters* thrusters = nullptr;
    Vec4 force = Vec4::Zero(), nu = Vec4::Zero();
    double psi = 0.0;
    int rows = 0;
    void write(const LogRow& row) override {
      if (row.t <= 60.0) return;
      force += thrusters->body_force(row.state->thrust());
      nu += row.state->nu();
      psi += row.state->eta()[3];
      ++rows;
    }
  } mean;
  mean.thrusters = &loop.thrusters();
  const SimulationResult result = simulate(loop, s.initial, s.simulation, &mean);
  ASSERT_TRUE(result.ok);
  ASSERT_GT(mean.rows, 19000);
  const Vec4 force = mean.force / mean.rows;
  const Vec4 nu = mean.nu / mean.rows;
  const double psi = mean.psi / mean.rows;
  for (int i = 0; i < kDof; ++i) EXPECT_NEAR(nu[i], 0.0, 1e-5) << i;

  // The analytic value: nu_c = J^T(psi) V_c, nu_r = -nu_c.
  const VehicleParameters& p = parameters.plant;
  const Vec3 v_c = OceanCurrent(parameters.current).constant();
  const double c = std::cos(psi), sn = std::sin(psi);
  const double u_r = -(c * v_c[0] + sn * v_c[1]);
  const double v_r = -(-sn * v_c[0] + c * v_c[1]);
  const double w_r = -v_c[2];
  const Vec4 expected(-(p.linear_damping.surge + p.quadratic_damping.surge * std::abs(u_r)) * u_r,
                      -(p.linear_damping.sway + p.quadratic_damping.sway * std::abs(v_r)) * v_r,
                      -(p.linear_damping.heave + p.quadratic_damping.heave * std::abs(w_r)) * w_r +
                          (p.buoyancy - p.weight),
                      (p.added_mass.surge - p.added_mass.sway) * u_r * v_r);  // Munk moment; r = 0
  const double size = expected.norm();
  for (int i = 0; i < kDof; ++i) {
    EXPECT_NEAR(force[i], expected[i], 5e-4 * size)
        << i << ": " << force.transpose() << " vs " << expected.transpose();
  }
}

// --- Scenario, CSV and bits.

Scenario short_paper(const std::string& extra) {
  return parse_scenario("simulation: {duration: 2, settling_time: 1}\n" + extra, "x.yaml");
}

// A current block of zeros is no current: the paper's plant, the same bits as no block.
TEST(PlantInCurrent, ZeroCurrentIsTheSameBitsAsNoCurrent) {
  const Scenario none = short_paper("");
  const Scenario zero = short_paper(
      "current: {speed: 0, direction: 1.2, vertical: 0, gauss_markov: {x: {seed: 9, "
      "time_constant: 3}, sample_period: 0.5}}\n");
  for (const char* name : {"antsmc", "ntsmc", "smc"}) {
    const SimulationResult a =
        simulate(ClosedLoop(none.loop_for(*none.find(name))), none.initial, none.simulation);
    const SimulationResult b =
        simulate(ClosedLoop(zero.loop_for(*zero.find(name))), zero.initial, zero.simulation);
    EXPECT_TRUE(test::same(a.final_state.x, b.final_state.x)) << name;
  }
  EXPECT_FALSE(CsvColumns::of(zero.loop).current);
}

TEST(PlantInCurrent, CsvHasTheCurrentColumnsOnlyWithACurrent) {
  const Scenario s = short_paper(
      "current: {speed: 0.3, direction: 0, gauss_markov: {y: {std: 0.05, time_constant: 10}}}\n");
  const CsvColumns columns = CsvColumns::of(s.loop_for(*s.find("antsmc")));
  ASSERT_TRUE(columns.current);
  const std::vector<std::string> names = columns.names();
  ASSERT_EQ(names.size(), 45u);
  EXPECT_EQ(names[42], "current_x");
  EXPECT_EQ(names[44], "current_z");
  const ClosedLoopState x;
  const ClosedLoopOutputs o;
  std::string row;
  append_csv_row(row, LogRow{1.0, &x, &o, nullptr}, columns);
  EXPECT_NE(row.find(",0.3,"), std::string::npos) << row;  // current_x = 0.3 (+ 0 north)
  EXPECT_EQ(CsvColumns::of(default_scenario().loop).names().size(), 42u);
}

std::string parse_error(const std::string& yaml) {
  try {
    parse_scenario(yaml, "x.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(PlantInCurrent, BadKeysNameFileLineKeyAndRange) {
  EXPECT_EQ(parse_error("current:\n  speed: -0.1\n"),
            "x.yaml:2:10: current.speed: -0.1 is out of range; allowed: speed >= 0");
  EXPECT_EQ(parse_error("current:\n  gauss_markov:\n    z: {time_constant: 0}\n"),
            "x.yaml:3:24: current.gauss_markov.z.time_constant: 0 is out of range; allowed: "
            "time_constant > 0");
  EXPECT_EQ(parse_error("current:\n  gauss_markov: {x: {std: -1}}\n"),
            "x.yaml:2:27: current.gauss_markov.x.std: -1 is out of range; allowed: std >= 0");
  EXPECT_EQ(parse_error("current:\n  gauss_markov: {sample_period: 0}\n"),
            "x.yaml:2:33: current.gauss_markov.sample_period: 0 is out of range; allowed: "
            "sample_period > 0");
  // The knot table over the run is bounded: refused when read, not when the run starts.
  const std::string knots =
      parse_error("current: {gauss_markov: {x: {std: 0.1}, sample_period: 1e-7}}\n");
  EXPECT_NE(knots.find(
                "x.yaml:1:56: current.gauss_markov.sample_period: 0.0000001 makes 500000002 knots"),
            std::string::npos)
      << knots;
  EXPECT_NE(knots.find("knots over simulation.duration = 50"), std::string::npos) << knots;
  const std::string unknown = parse_error("current: {sped: 1}\n");
  EXPECT_NE(unknown.find("x.yaml:1:11"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("current.sped"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("speed"), std::string::npos) << unknown;
}

TEST(PlantInCurrent, WrittenScenarioReadsBackTheCurrent) {
  const Scenario s = short_paper(
      "current: {speed: 0.25, direction: -1.5, vertical: 0.01, gauss_markov: {x: {std: 0.05, "
      "time_constant: 30, seed: 42, limit: 0.2}, sample_period: 0.2}}\n");
  const Scenario back = parse_scenario(to_yaml(s), "back.yaml");
  const CurrentParameters& a = s.loop.current;
  const CurrentParameters& b = back.loop.current;
  EXPECT_EQ(a.speed, b.speed);
  EXPECT_EQ(a.direction, b.direction);
  EXPECT_EQ(a.vertical, b.vertical);
  EXPECT_EQ(b.gauss_markov.x.std, 0.05);
  EXPECT_EQ(b.gauss_markov.x.time_constant, 30.0);
  EXPECT_EQ(b.gauss_markov.x.seed, 42u);
  EXPECT_EQ(b.gauss_markov.x.limit, 0.2);
  EXPECT_EQ(b.gauss_markov.y.seed, 2u);
  EXPECT_EQ(b.gauss_markov.sample_period, 0.2);
}

// The shipped study draws the current through the scenario's keys: each sample's plant has a
// current of the drawn speed in [0, 0.5] m/s and direction in [-pi, pi], the Gauss-Markov part
// off (the study's `set`), and the run's horizon.
TEST(PlantInCurrent, ShippedStudyDrawsTheCurrentsSpeedAndDirection) {
  const Study study = load_study(ROVSMC_SOURCE_DIR "/studies/current_heavy.yaml");
  ASSERT_EQ(study.vary.size(), 2u);
  EXPECT_NE(study.base_file.find("scenarios/bluerov2_heavy_current.yaml"), std::string::npos);
  std::vector<double> speeds, directions;
  for (const std::int64_t i : {0, 1, 2, 50, 99}) {
    const Scenario s = sample_scenario(study, draw_sample(study, i));
    const CurrentParameters& c = s.loop_for(*s.find("antsmc")).current;
    EXPECT_GE(c.speed, 0.0);
    EXPECT_LE(c.speed, 0.5);
    EXPECT_GE(c.direction, -std::numbers::pi);
    EXPECT_LE(c.direction, std::numbers::pi);
    EXPECT_FALSE(c.gauss_markov.enabled());
    EXPECT_EQ(c.horizon, s.simulation.duration);
    speeds.push_back(c.speed);
    directions.push_back(c.direction);
  }
  EXPECT_NE(speeds[0], speeds[1]);
  EXPECT_NE(directions[0], directions[1]);
}

}  // namespace
}  // namespace rovsmc
