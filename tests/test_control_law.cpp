// The single control law of eqs. (37)-(41) and its presets: Table II's gains, and the law
// reducing to eq. (63) (NTSMC) and eq. (64) (SMC). The reference computations are written out
// here with Eigen matrices, independently of the law's implementation; only VehicleModel is
// used, for C0(nu) nu, D0(nu) nu and g0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "rovsmc/control_law.hpp"
#include "rovsmc/presets.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {
namespace {

// ---- Independent reference implementation ------------------------------------------------

double ref_sgn(double x) {
  return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0);
}
double ref_sig(double x, double a) {
  return std::pow(std::abs(x), a) * ref_sgn(x);
}

Mat4 ref_j(double psi) {
  Mat4 j;
  // clang-format off
  j << std::cos(psi), -std::sin(psi), 0, 0,
       std::sin(psi),  std::cos(psi), 0, 0,
       0, 0, 1, 0,
       0, 0, 0, 1;
  // clang-format on
  return j;
}

// J_dot = r dJ/dpsi.
Mat4 ref_j_dot(double psi, double r) {
  Mat4 dj = Mat4::Zero();
  dj(0, 0) = -std::sin(psi);
  dj(0, 1) = -std::cos(psi);
  dj(1, 0) = std::cos(psi);
  dj(1, 1) = -std::sin(psi);
  return r * dj;
}

// M0 = diag(m - X_udot, m - Y_vdot, m - Z_wdot, I_z - N_rdot) of the nominal parameters.
Mat4 ref_m0(const VehicleParameters& p) {
  Mat4 m = Mat4::Zero();
  m(0, 0) = p.mass - p.added_mass.surge;
  m(1, 1) = p.mass - p.added_mass.sway;
  m(2, 2) = p.mass - p.added_mass.heave;
  m(3, 3) = p.inertia_z - p.added_mass.yaw;
  return m;
}

struct LawState {
  Vec4 eta_hat, nu_hat;
  double psi = 0.0;
  SignalSample reference;
  Vec4 gain;
};

enum class Switch { kSign, kBoundaryLayer };

// tau = M0 J^T (eta_d_ddot - J_dot nu_hat - (k1 s + k2 sig(s)^phi + sig(e2)^(2-alpha)) / (beta
//       alpha) - K switch(s)) + C0 nu_hat + D0 nu_hat + g0,  s = e1 + beta sig(e2)^alpha.
struct Reference {
  Vec4 tau;
  Vec4 s;
};
Reference reference_law(const VehicleParameters& nominal_parameters, const ControlLawParameters& p,
                        const LawState& x) {
  const VehicleModel nominal(nominal_parameters);
  const Mat4 j = ref_j(x.psi);
  const Mat4 j_dot = ref_j_dot(x.psi, x.nu_hat[3]);
  const Mat4 m0 = ref_m0(nominal_parameters);
  const Vec4 e1 = x.eta_hat - x.reference.value;
  const Vec4 e2 = j * x.nu_hat - x.reference.rate;
  Vec4 s, bracket;
  for (int i = 0; i < 4; ++i) {
    s[i] = e1[i] + p.beta[i] * ref_sig(e2[i], p.alpha[i]);
    const double sw = p.boundary_layer[i] > 0.0
                          ? std::max(-1.0, std::min(1.0, s[i] / p.boundary_layer[i]))
                          : ref_sgn(s[i]);
    bracket[i] =
        (p.k1[i] * s[i] + p.k2[i] * ref_sig(s[i], p.phi[i]) + ref_sig(e2[i], 2.0 - p.alpha[i])) /
            (p.beta[i] * p.alpha[i]) +
        x.gain[i] * sw;
  }
  const Mat4 c0 = nominal.coriolis(x.nu_hat);
  const Mat4 d0 = nominal.damping_matrix(x.nu_hat);
  const Vec4 tau = m0 * j.transpose() * (x.reference.acceleration - j_dot * x.nu_hat - bracket) +
                   c0 * x.nu_hat + d0 * x.nu_hat + nominal.restoring();
  return {tau, s};
}

// ---- Helpers -------------------------------------------------------------------------------

VehicleParameters nominal_parameters() {
  return scaled(VehicleParameters{}, 0.8);
}

Vec4 random_vec4(std::mt19937& rng, double bound) {
  std::uniform_real_distribution<double> d(-bound, bound);
  return Vec4(d(rng), d(rng), d(rng), d(rng));
}

LawState random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> heading(-3.5, 3.5);
  std::uniform_real_distribution<double> gain(0.0, 5.0);
  LawState x;
  x.eta_hat = random_vec4(rng, 0.5);
  x.nu_hat = random_vec4(rng, 0.5);
  x.psi = heading(rng);
  x.reference.value = random_vec4(rng, 0.2);
  x.reference.rate = random_vec4(rng, 0.1);
  x.reference.acceleration = random_vec4(rng, 0.05);
  x.gain = Vec4(gain(rng), gain(rng), gain(rng), gain(rng));
  return x;
}

ControlOutput evaluate(const ControlLaw& law, const LawState& x) {
  ControlOutput out;
  law.evaluate(x.eta_hat, x.nu_hat, std::cos(x.psi), std::sin(x.psi), x.reference, x.gain, out);
  return out;
}

// |a - b| <= 1e-12 max(1, |b|), element-wise scale taken from the largest entry.
void expect_close(const Vec4& actual, const Vec4& expected, const char* what) {
  const double scale = std::max(1.0, expected.cwiseAbs().maxCoeff());
  EXPECT_LE((actual - expected).cwiseAbs().maxCoeff(), 1e-12 * scale)
      << what << "\n actual   " << actual.transpose() << "\n expected " << expected.transpose();
}

void expect_law_matches_reference(const ControlLawParameters& p, std::uint32_t seed, int n) {
  const ControlLaw law(VehicleModel(nominal_parameters()), p);
  std::mt19937 rng(seed);
  for (int k = 0; k < n; ++k) {
    const LawState x = random_state(rng);
    const ControlOutput out = evaluate(law, x);
    const Reference ref = reference_law(nominal_parameters(), p, x);
    expect_close(out.tau, ref.tau, "tau");
    expect_close(out.sliding_variable, ref.s, "s");
  }
}

// ---- Presets: Table II -------------------------------------------------------------------

TEST(Presets, AntsmcIsTableTwo) {
  const ControllerParameters c = antsmc_preset();
  EXPECT_EQ(c.observer.gamma1, Vec4::Constant(8.0));
  EXPECT_TRUE(c.observer.gamma2.adaptive);
  EXPECT_EQ(c.observer.gamma2.initial, Vec4::Zero());
  EXPECT_EQ(c.observer.gamma2.rate, Vec4::Constant(9.0));      // p0
  EXPECT_EQ(c.observer.gamma2.leakage, Vec4::Constant(0.05));  // eps0
  EXPECT_EQ(c.observer.filter_time_constant, 0.005);
  EXPECT_TRUE(c.law.gain.adaptive);
  EXPECT_EQ(c.law.gain.initial, Vec4::Zero());
  EXPECT_EQ(c.law.gain.rate, Vec4::Constant(9.0));      // p
  EXPECT_EQ(c.law.gain.leakage, Vec4::Constant(0.05));  // eps
  EXPECT_EQ(c.law.beta, Vec4::Constant(1.0));
  EXPECT_EQ(c.law.alpha, Vec4::Constant(9.0 / 7.0));
  EXPECT_EQ(c.law.k1, Vec4::Constant(1.0));
  EXPECT_EQ(c.law.k2, Vec4::Constant(1.0));
  EXPECT_EQ(c.law.phi, Vec4::Constant(3.0 / 7.0));
  EXPECT_EQ(c.law.boundary_layer, Vec4::Zero());
}

TEST(Presets, NtsmcIsTableTwo) {
  const ControllerParameters c = ntsmc_preset();
  EXPECT_EQ(c.observer.gamma1, Vec4::Constant(8.0));
  EXPECT_FALSE(c.observer.gamma2.adaptive);
  EXPECT_EQ(c.observer.gamma2.initial, Vec4::Constant(3.0));
  EXPECT_EQ(c.observer.filter_time_constant, 0.005);
  EXPECT_FALSE(c.law.gain.adaptive);
  EXPECT_EQ(c.law.gain.initial, Vec4::Constant(3.0));  // K
  EXPECT_EQ(c.law.beta, Vec4::Constant(1.0));
  EXPECT_EQ(c.law.alpha, Vec4::Constant(9.0 / 7.0));
  EXPECT_EQ(c.law.k1, Vec4::Zero());
  EXPECT_EQ(c.law.k2, Vec4::Zero());
  EXPECT_EQ(c.law.boundary_layer, Vec4::Zero());
}

TEST(Presets, SmcIsTableTwo) {
  const ControllerParameters c = smc_preset();
  EXPECT_EQ(c.observer.gamma1, Vec4::Constant(8.0));
  EXPECT_FALSE(c.observer.gamma2.adaptive);
  EXPECT_EQ(c.observer.gamma2.initial, Vec4::Constant(3.0));
  EXPECT_FALSE(c.law.gain.adaptive);
  EXPECT_EQ(c.law.gain.initial, Vec4::Constant(3.0));
  EXPECT_EQ(c.law.beta, Vec4::Constant(1.0));
  EXPECT_EQ(c.law.alpha, Vec4::Constant(1.0));
  EXPECT_EQ(c.law.k1, Vec4::Zero());
  EXPECT_EQ(c.law.k2, Vec4::Zero());
  EXPECT_EQ(c.law.boundary_layer, Vec4::Zero());
}

TEST(Presets, ByName) {
  ASSERT_TRUE(preset("antsmc").has_value());
  ASSERT_TRUE(preset("ntsmc").has_value());
  ASSERT_TRUE(preset("smc").has_value());
  EXPECT_FALSE(preset("ANTSMC").has_value());
  ASSERT_TRUE(preset("pid").has_value());  // ArduSub's baseline (docs/baselines.md)
  EXPECT_EQ(preset("pid")->law_type, LawType::pid);
  EXPECT_FALSE(preset("PID").has_value());
  EXPECT_FALSE(preset("").has_value());
  EXPECT_TRUE(preset("antsmc")->law.gain.adaptive);
  EXPECT_EQ(preset("smc")->law.alpha, Vec4::Constant(1.0));
  EXPECT_EQ(preset("ntsmc")->law.alpha, Vec4::Constant(9.0 / 7.0));
}

// ---- The law -------------------------------------------------------------------------------

// Eq. (63), written out: tau = M0 J^T(eta_d_ddot - J_dot nu_hat - sig(e2)^(2-a)/(b a)
// - K sgn(s)) + C0 nu_hat + D0 nu_hat + g0, with s = e1 + b sig(e2)^a.
TEST(ControlLaw, NtsmcPresetIsEquationSixtyThree) {
  const ControlLawParameters p = ntsmc_preset().law;
  const VehicleParameters np = nominal_parameters();
  const VehicleModel nominal(np);
  const ControlLaw law(nominal, p);
  const double alpha = 9.0 / 7.0, beta = 1.0;
  std::mt19937 rng(63);
  for (int k = 0; k < 500; ++k) {
    LawState x = random_state(rng);
    x.gain = Vec4::Constant(3.0);
    const Mat4 j = ref_j(x.psi);
    const Vec4 e1 = x.eta_hat - x.reference.value;
    const Vec4 e2 = j * x.nu_hat - x.reference.rate;
    Vec4 s, term, sign_s;
    for (int i = 0; i < 4; ++i) {
      s[i] = e1[i] + beta * ref_sig(e2[i], alpha);
      term[i] = ref_sig(e2[i], 2.0 - alpha) / (beta * alpha);
      sign_s[i] = ref_sgn(s[i]);
    }
    const Vec4 expected = ref_m0(np) * j.transpose() *
                              (x.reference.acceleration - ref_j_dot(x.psi, x.nu_hat[3]) * x.nu_hat -
                               term - 3.0 * sign_s) +
                          nominal.coriolis(x.nu_hat) * x.nu_hat +
                          nominal.damping_matrix(x.nu_hat) * x.nu_hat + nominal.restoring();
    const ControlOutput out = evaluate(law, x);
    expect_close(out.tau, expected, "eq. (63)");
    expect_close(out.sliding_variable, s, "s");
  }
}

// Eq. (64), written out: alpha = 1, so s = e1 + b e2 and the e2 term is e2 / b.
TEST(ControlLaw, SmcPresetIsEquationSixtyFour) {
  const ControlLawParameters p = smc_preset().law;
  const VehicleParameters np = nominal_parameters();
  const VehicleModel nominal(np);
  const ControlLaw law(nominal, p);
  std::mt19937 rng(64);
  for (int k = 0; k < 500; ++k) {
    LawState x = random_state(rng);
    x.gain = Vec4::Constant(3.0);
    const Mat4 j = ref_j(x.psi);
    const Vec4 e1 = x.eta_hat - x.reference.value;
    const Vec4 e2 = j * x.nu_hat - x.reference.rate;
    const Vec4 s = e1 + e2;  // beta = 1
    Vec4 sign_s;
    for (int i = 0; i < 4; ++i) sign_s[i] = ref_sgn(s[i]);
    const Vec4 expected = ref_m0(np) * j.transpose() *
                              (x.reference.acceleration - ref_j_dot(x.psi, x.nu_hat[3]) * x.nu_hat -
                               e2 - 3.0 * sign_s) +
                          nominal.coriolis(x.nu_hat) * x.nu_hat +
                          nominal.damping_matrix(x.nu_hat) * x.nu_hat + nominal.restoring();
    const ControlOutput out = evaluate(law, x);
    expect_close(out.tau, expected, "eq. (64)");
    expect_close(out.sliding_variable, s, "s");
  }
}

// ANTSMC: the k1 s + k2 sig(s)^phi reaching terms, with the adaptive K's current value.
TEST(ControlLaw, AntsmcPresetIncludesThePowerReachingTerms) {
  const ControlLawParameters p = antsmc_preset().law;
  const VehicleParameters np = nominal_parameters();
  const VehicleModel nominal(np);
  const ControlLaw law(nominal, p);
  const ControlLaw ntsmc(nominal, ntsmc_preset().law);
  const double alpha = 9.0 / 7.0, phi = 3.0 / 7.0;
  std::mt19937 rng(41);
  for (int k = 0; k < 500; ++k) {
    const LawState x = random_state(rng);
    const Mat4 j = ref_j(x.psi);
    const Vec4 e1 = x.eta_hat - x.reference.value;
    const Vec4 e2 = j * x.nu_hat - x.reference.rate;
    Vec4 s, bracket;
    for (int i = 0; i < 4; ++i) {
      s[i] = e1[i] + ref_sig(e2[i], alpha);
      bracket[i] = (s[i] + ref_sig(s[i], phi) + ref_sig(e2[i], 2.0 - alpha)) / alpha +
                   x.gain[i] * ref_sgn(s[i]);
    }
    const Vec4 expected =
        ref_m0(np) * j.transpose() *
            (x.reference.acceleration - ref_j_dot(x.psi, x.nu_hat[3]) * x.nu_hat - bracket) +
        nominal.coriolis(x.nu_hat) * x.nu_hat + nominal.damping_matrix(x.nu_hat) * x.nu_hat +
        nominal.restoring();
    const ControlOutput out = evaluate(law, x);
    expect_close(out.tau, expected, "ANTSMC");
    // Against NTSMC at the same state and K, the difference is exactly the reaching terms.
    Vec4 reaching;
    for (int i = 0; i < 4; ++i) reaching[i] = (s[i] + ref_sig(s[i], phi)) / alpha;
    const Vec4 difference = evaluate(law, x).tau - evaluate(ntsmc, x).tau;
    expect_close(difference, -ref_m0(np) * j.transpose() * reaching, "ANTSMC - NTSMC");
  }
}

TEST(ControlLaw, ArbitraryPerDofParametersMatchEquationsThirtySevenToFortyOne) {
  ControlLawParameters p;
  p.alpha = Vec4(1.1, 1.5, 1.9, 9.0 / 7.0);
  p.beta = Vec4(0.5, 2.0, 1.3, 0.8);
  p.k1 = Vec4(0.3, 1.0, 2.0, 0.0);
  p.k2 = Vec4(1.5, 0.0, 0.7, 2.0);
  p.phi = Vec4(0.2, 0.5, 0.9, 3.0 / 7.0);
  expect_law_matches_reference(p, 3741, 500);
  p.boundary_layer = Vec4(0.02, 0.1, 0.5, 1.0);
  expect_law_matches_reference(p, 3742, 500);
}

TEST(ControlLaw, PresetsMatchTheGeneralReference) {
  expect_law_matches_reference(antsmc_preset().law, 1, 200);
  expect_law_matches_reference(ntsmc_preset().law, 2, 200);
  expect_law_matches_reference(smc_preset().law, 3, 200);
}

// Builds a state whose sliding variable is exactly s_target: pick e2, then e1 = s - b sig(e2)^a.
LawState state_with_surface(const ControlLawParameters& p, const Vec4& s_target, const Vec4& e2,
                            double psi) {
  LawState x;
  x.psi = psi;
  x.reference.value = Vec4(0.05, -0.03, 0.02, 0.1);
  x.reference.rate = Vec4(0.01, 0.02, -0.01, 0.005);
  x.reference.acceleration = Vec4(-0.002, 0.001, 0.003, -0.001);
  x.gain = Vec4(3.0, 2.0, 1.0, 4.0);
  Vec4 e1;
  for (int i = 0; i < 4; ++i) e1[i] = s_target[i] - p.beta[i] * ref_sig(e2[i], p.alpha[i]);
  x.eta_hat = x.reference.value + e1;
  x.nu_hat = ref_j(psi).transpose() * (x.reference.rate + e2);
  return x;
}

// Eq. (65): a boundary layer Delta replaces sgn(s) by sat(s / Delta).
TEST(ControlLaw, BoundaryLayerReplacesSignBySaturation) {
  const double delta = 0.02;
  for (const ControllerParameters& preset_parameters :
       {antsmc_preset(), ntsmc_preset(), smc_preset()}) {
    ControlLawParameters with_layer = preset_parameters.law;
    with_layer.boundary_layer = Vec4::Constant(delta);
    const ControlLawParameters without_layer = preset_parameters.law;
    const VehicleModel nominal(nominal_parameters());
    const ControlLaw layered(nominal, with_layer);
    const ControlLaw sign(nominal, without_layer);
    const Vec4 e2(0.03, -0.02, 0.01, -0.04);

    // Inside the layer, |s| < Delta: switch = s / Delta, not sgn(s).
    const Vec4 s_inside(0.005, -0.012, 0.0199, -0.001);
    const LawState inside = state_with_surface(with_layer, s_inside, e2, 0.6);
    const ControlOutput out_inside = evaluate(layered, inside);
    expect_close(out_inside.sliding_variable, s_inside, "s inside");
    const Reference ref_inside = reference_law(nominal_parameters(), with_layer, inside);
    expect_close(out_inside.tau, ref_inside.tau, "tau inside the layer");
    // tau_3 differs from the sgn law by -M0 J^T K (s/Delta - sgn s).
    const Mat4 m0 = ref_m0(nominal_parameters());
    Vec4 change;
    for (int i = 0; i < 4; ++i) {
      change[i] = inside.gain[i] * (s_inside[i] / delta - ref_sgn(s_inside[i]));
    }
    const Vec4 expected_difference = -m0 * ref_j(inside.psi).transpose() * change;
    ASSERT_GT(expected_difference.cwiseAbs().maxCoeff(), 0.1);
    expect_close(out_inside.tau - evaluate(sign, inside).tau, expected_difference,
                 "layer - sgn inside");

    // Outside the layer, |s| > Delta: sat(s / Delta) = sgn(s), the two laws agree.
    const Vec4 s_outside(0.05, -0.021, 0.3, -1.0);
    const LawState outside = state_with_surface(with_layer, s_outside, e2, -2.1);
    const ControlOutput out_outside = evaluate(layered, outside);
    expect_close(out_outside.sliding_variable, s_outside, "s outside");
    expect_close(out_outside.tau, reference_law(nominal_parameters(), with_layer, outside).tau,
                 "tau outside the layer");
    expect_close(out_outside.tau, evaluate(sign, outside).tau, "layer = sgn outside");
  }
}

TEST(ControlLaw, ZeroSurfaceGivesNoSwitchingForce) {
  // On s = 0 the switching term vanishes (sgn(0) = 0): K does not change tau. With psi = 0
  // (J = I exactly), eta_hat = eta_d and nu_hat = eta_d_dot, e1 = e2 = s = 0 exactly.
  const ControlLawParameters p = ntsmc_preset().law;
  const VehicleParameters np = nominal_parameters();
  const VehicleModel nominal(np);
  const ControlLaw law(nominal, p);
  LawState x;
  x.psi = 0.0;
  x.reference.value = Vec4(0.05, -0.03, 0.02, 0.1);
  x.reference.rate = Vec4(0.01, 0.02, -0.01, 0.005);
  x.reference.acceleration = Vec4(-0.002, 0.001, 0.003, -0.001);
  x.eta_hat = x.reference.value;
  x.nu_hat = x.reference.rate;
  x.gain = Vec4::Constant(3.0);
  const ControlOutput out = evaluate(law, x);
  EXPECT_EQ(out.sliding_variable, Vec4::Zero());
  x.gain = Vec4::Constant(100.0);
  EXPECT_EQ(evaluate(law, x).tau, out.tau);
  // And tau is the feed-forward part alone: M0 (eta_d_ddot - J_dot nu_hat) + C0 + D0 + g0.
  const Vec4 expected =
      ref_m0(np) * (x.reference.acceleration - ref_j_dot(0.0, x.nu_hat[3]) * x.nu_hat) +
      nominal.coriolis(x.nu_hat) * x.nu_hat + nominal.damping_matrix(x.nu_hat) * x.nu_hat +
      nominal.restoring();
  expect_close(out.tau, expected, "feed-forward on s = 0");
}

// With the same exponent on every DOF the powers run on four lanes at once (packet.hpp); with
// different ones, per DOF. Both give the same numbers bit for bit: a law whose last DOF alone
// has another alpha (or phi) agrees exactly with the uniform one on the first three.
TEST(ControlLaw, UniformAndPerDofExponentsGiveTheSameBits) {
  std::mt19937 rng(64);
  const ControlLawParameters uniform = antsmc_preset().law;  // alpha 9/7, phi 3/7 on all DOF
  ControlLawParameters other_alpha = uniform;
  other_alpha.alpha[3] = 11.0 / 7.0;
  ControlLawParameters other_phi = uniform;
  other_phi.phi[3] = 0.5;  // std::pow on that DOF
  ControlLawParameters with_layer = uniform;
  with_layer.boundary_layer[1] = 0.05;  // and a boundary layer on one DOF
  ControlLawParameters with_layer_other_alpha = with_layer;
  with_layer_other_alpha.alpha[3] = 1.5;
  const ControlLaw a(VehicleModel(nominal_parameters()), uniform);
  const ControlLaw b(VehicleModel(nominal_parameters()), other_alpha);
  const ControlLaw c(VehicleModel(nominal_parameters()), other_phi);
  const ControlLaw d(VehicleModel(nominal_parameters()), with_layer);
  const ControlLaw e(VehicleModel(nominal_parameters()), with_layer_other_alpha);
  for (int k = 0; k < 2000; ++k) {
    const LawState x = random_state(rng);
    const ControlOutput oa = evaluate(a, x);
    const ControlOutput ob = evaluate(b, x);
    const ControlOutput oc = evaluate(c, x);
    const ControlOutput od = evaluate(d, x);
    const ControlOutput oe = evaluate(e, x);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(oa.sliding_variable[i], ob.sliding_variable[i]) << i;
      EXPECT_EQ(oa.sliding_variable[i], oc.sliding_variable[i]) << i;
      EXPECT_EQ(od.sliding_variable[i], oe.sliding_variable[i]) << i;
    }
    // tau mixes the DOF through J^T and the Coriolis terms; heave (i = 2) does not.
    EXPECT_EQ(oa.tau[2], ob.tau[2]);
    EXPECT_EQ(oa.tau[2], oc.tau[2]);
    EXPECT_EQ(od.tau[2], oe.tau[2]);
  }
}

}  // namespace
}  // namespace rovsmc
