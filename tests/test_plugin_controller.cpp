// Controller plugins (plugin_controller.hpp, rovsmc_plugin.h): the example PD plugin
// (examples/plugin/pd_plugin.c) against its formula computed here, its gravity compensation
// holding a buoyant vehicle at depth with zero error (and the analytic offset without it), the
// parameters and the vehicle reaching the plugin, reset, move; every load error naming the
// library and the problem; faults of an update (non-finite tau or thrust, an error code, a wrong
// thrust count) as ok = false; and the --allow-plugin rule on canonical paths.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "rovsmc/plugin_controller.hpp"
#include "rovsmc/vehicle.hpp"

namespace rovsmc {
namespace {

namespace fs = std::filesystem;

const fs::path kPd = ROVSMC_PD_PLUGIN;
const fs::path kMissingUpdate = ROVSMC_MISSING_UPDATE_PLUGIN;
const fs::path kWrongAbi = ROVSMC_WRONG_ABI_PLUGIN;
const fs::path kOldAbi = ROVSMC_OLD_ABI_PLUGIN;
const fs::path kFaulty = ROVSMC_FAULTY_PLUGIN;

constexpr double kPeriod = 0.01;  // [s]
constexpr int kThrusters = 5;     // POLARIS's layout

rovsmc_plugin_vehicle polaris() {
  return plugin_vehicle(VehicleModel(VehicleParameters{}), kThrusters);
}

SignalSample reference(const Vec4& value, const Vec4& rate, const Vec4& acceleration) {
  return SignalSample{value, rate, acceleration};
}

testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// The message of the PluginError load throws ("" if it does not throw).
std::string load_error(const fs::path& library, const std::vector<PluginParameter>& parameters,
                       double period = kPeriod) {
  try {
    PluginController::load(library, parameters, polaris(), period);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

// --- the PD example ---------------------------------------------------------------------------

// pd_plugin.c's law written again: the filtered finite-difference rate, the PD in the earth
// frame, J(psi)^T, plus g.
struct PdByHand {
  Vec4 kp, kd;
  double filter_time_constant;
  Vec4 restoring;
  bool have_previous = false;
  Vec4 previous = Vec4::Zero();
  Vec4 rate = Vec4::Zero();

  Vec4 update(const Vec4& eta, const SignalSample& r) {
    const double a = kPeriod / (kPeriod + filter_time_constant);
    if (have_previous) {
      Vec4 difference = eta - previous;
      difference[3] = std::remainder(difference[3], 2.0 * std::numbers::pi);
      rate += a * (difference / kPeriod - rate);
    }
    previous = eta;
    have_previous = true;
    Vec4 e = r.value - eta;
    e[3] = std::remainder(e[3], 2.0 * std::numbers::pi);
    const Vec4 f = kp.cwiseProduct(e) + kd.cwiseProduct(r.rate - rate);
    return rotation(eta[3]).transpose() * f + restoring;
  }
};

// Five samples: headings on both sides of +-pi (the error and the rate wrap), a moving reference.
struct Sample {
  double t;
  Vec4 eta;
  SignalSample r;
};
std::vector<Sample> samples() {
  const Vec4 acc(0.1, -0.2, 0.3, -0.4);
  return {
      {0.00, Vec4(0.1, -0.2, 1.0, 3.10),
       reference(Vec4(0.5, 0.3, 1.5, -3.10), Vec4(0.1, 0.0, -0.2, 0.3), acc)},
      {0.01, Vec4(0.102, -0.199, 1.003, -3.13),
       reference(Vec4(0.501, 0.3, 1.498, -3.097), Vec4(0.1, 0.0, -0.2, 0.3), acc)},
      {0.02, Vec4(0.105, -0.197, 1.004, -3.10),
       reference(Vec4(0.502, 0.3, 1.496, -3.094), Vec4(0.1, 0.01, -0.2, 0.3), acc)},
      {0.03, Vec4(0.109, -0.196, 1.006, 0.2),
       reference(Vec4(0.503, 0.3, 1.494, 0.5), Vec4(0.1, 0.02, -0.2, 0.3), acc)},
      {0.04, Vec4(0.110, -0.195, 1.007, 0.21),
       reference(Vec4(0.504, 0.3, 1.492, 0.5), Vec4(0.1, 0.03, -0.2, 0.3), acc)},
  };
}

TEST(PluginController, PdExampleMatchesItsFormula) {
  const std::vector<PluginParameter> parameters{{"kp", {30.0, 25.0, 40.0, 6.0}},
                                                {"kd", {12.0, 11.0, 15.0, 2.5}},
                                                {"velocity_filter_time_constant", {0.02}}};
  const rovsmc_plugin_vehicle vehicle = polaris();
  PluginController pd = PluginController::load(kPd, parameters, vehicle, kPeriod);
  PdByHand expected{Vec4(30.0, 25.0, 40.0, 6.0), Vec4(12.0, 11.0, 15.0, 2.5), 0.02,
                    VehicleModel(VehicleParameters{}).restoring()};
  EXPECT_EQ(expected.restoring[2], 50.4 - 50.0);  // W_B - W of Table I: buoyant
  for (const Sample& s : samples()) {
    const PluginResult result = pd.update(s.t, s.eta, s.r);
    ASSERT_TRUE(result.ok) << plugin_fault_text(result.fault);
    EXPECT_EQ(result.thrust_count, 0);
    const Vec4 tau = expected.update(s.eta, s.r);
    for (int i = 0; i < kDof; ++i) EXPECT_NEAR(result.tau[i], tau[i], 1e-12) << s.t << " " << i;
  }
}

TEST(PluginController, PdDefaultsAreTheDocumentedGains) {
  PluginController pd = PluginController::load(kPd, {}, polaris(), kPeriod);
  PdByHand expected{Vec4(20.0, 20.0, 20.0, 5.0), Vec4(10.0, 10.0, 10.0, 2.0), 0.05,
                    VehicleModel(VehicleParameters{}).restoring()};
  for (const Sample& s : samples()) {
    const Vec4 tau = expected.update(s.eta, s.r);
    const PluginResult result = pd.update(s.t, s.eta, s.r);
    ASSERT_TRUE(result.ok);
    for (int i = 0; i < kDof; ++i) EXPECT_NEAR(result.tau[i], tau[i], 1e-12) << s.t << " " << i;
  }
}

TEST(PluginController, ResetRestartsTheRateEstimate) {
  PluginController pd = PluginController::load(kPd, {}, polaris(), kPeriod);
  std::vector<Vec4> first;
  for (const Sample& s : samples()) first.push_back(pd.update(s.t, s.eta, s.r).tau);
  pd.reset();
  std::size_t k = 0;
  for (const Sample& s : samples()) {
    const Vec4 again = pd.update(s.t, s.eta, s.r).tau;
    EXPECT_EQ(again, first[k]) << k;  // the same bits: the state is as after load
    ++k;
  }
  // Without the reset the third sequence would start from the last sample's rate estimate.
  const std::vector<Sample> all = samples();
  const Sample& s0 = all.front();
  const Vec4 continued = pd.update(s0.t, s0.eta, s0.r).tau;
  EXPECT_NE(continued, first.front());
}

TEST(PluginController, InstancesOfOneLibraryDoNotShareState) {
  // Two PD instances of the one library (dlopen shares its globals), updated in turn with
  // different measurements, give what each gives alone.
  PluginController alone = PluginController::load(kPd, {}, polaris(), kPeriod);
  std::vector<Vec4> expected;
  for (const Sample& s : samples()) expected.push_back(alone.update(s.t, s.eta, s.r).tau);
  PluginController a = PluginController::load(kPd, {}, polaris(), kPeriod);
  PluginController b = PluginController::load(kPd, {}, polaris(), kPeriod);
  std::size_t k = 0;
  for (const Sample& s : samples()) {
    b.update(s.t, -s.eta, s.r);
    EXPECT_EQ(a.update(s.t, s.eta, s.r).tau, expected[k]) << k;
    ++k;
  }
}

// The loop closed on the vehicle model (M nu_dot + C nu + D nu + g = tau, eta_dot = J nu), the
// plugin at 100 Hz, the plant by Euler at 1 kHz with tau held: from an offset start to a fixed
// set-point. With the nominal model's g (= the plant's) the buoyant vehicle is held at depth with
// no error; with g = 0 passed to the plugin, PD alone leaves the offset e_z = g_z / Kp_z (the
// vehicle floats 2 cm high): the sign of the compensation is right.
Vec4 settled_error(rovsmc_plugin_vehicle vehicle) {
  const VehicleModel plant{VehicleParameters{}};
  PluginController pd = PluginController::load(kPd, {}, vehicle, kPeriod);
  const Vec4 target(0.0, 0.0, 1.0, 0.0);
  const SignalSample r = reference(target, Vec4::Zero(), Vec4::Zero());
  Vec4 eta(0.5, -0.3, 1.4, 0.4);
  Vec4 nu = Vec4::Zero();
  const double h = kPeriod / 10.0;
  for (int k = 0; k < 6000; ++k) {  // 60 s
    const PluginResult result = pd.update(k * kPeriod, eta, r);
    EXPECT_TRUE(result.ok);
    for (int j = 0; j < 10; ++j) {
      const Vec4 eta_dot = rotation(eta[3]) * nu;
      nu += h * plant.acceleration(nu, result.tau);
      eta += h * eta_dot;
    }
  }
  return target - eta;
}

TEST(PluginController, PdGravityCompensationHoldsDepth) {
  const rovsmc_plugin_vehicle vehicle = polaris();
  const Vec4 compensated = settled_error(vehicle);
  EXPECT_LT(compensated.cwiseAbs().maxCoeff(), 1e-6) << compensated.transpose();

  rovsmc_plugin_vehicle no_restoring = vehicle;
  no_restoring.restoring[2] = 0.0;
  const Vec4 plain_pd = settled_error(no_restoring);
  EXPECT_NEAR(plain_pd[2], vehicle.restoring[2] / 20.0, 1e-6);  // g_z / Kp_z = 0.02 m
  EXPECT_LT(plain_pd.head<2>().cwiseAbs().maxCoeff(), 1e-6);
}

// --- parameters, vehicle, period ----------------------------------------------------------------

TEST(PluginController, CreateAndUpdateSeeTheParametersVehicleAndTime) {
  rovsmc_plugin_vehicle vehicle = polaris();
  vehicle.thruster_count = 8;
  PluginController echo = PluginController::load(kFaulty, {{"echo", {1.0}}}, vehicle, 0.0025);
  EXPECT_EQ(echo.period(), 0.0025);
  EXPECT_TRUE(echo.library().is_absolute());
  const PluginResult result =
      echo.update(12.5, Vec4::Zero(), reference(Vec4::Zero(), Vec4::Zero(), Vec4::Zero()));
  ASSERT_TRUE(result.ok);
  EXPECT_EQ(result.tau, Vec4(0.0025, 8.0, 50.4 - 50.0, 12.5));
}

TEST(PluginController, VehicleDataIsTheNominalModel) {
  const VehicleModel nominal(scaled(VehicleParameters{}, 0.8));
  const rovsmc_plugin_vehicle v = plugin_vehicle(nominal, kThrusters);
  EXPECT_EQ(v.mass, 0.8 * 5.1);
  EXPECT_EQ(v.buoyancy - v.weight, nominal.restoring()[2]);
  for (int i = 0; i < kDof; ++i) {
    EXPECT_EQ(v.inertia[i], nominal.inertia()[i]);
    EXPECT_EQ(v.restoring[i], nominal.restoring()[i]);
    EXPECT_EQ(v.added_mass[i], nominal.parameters().added_mass.vec()[i]);
    EXPECT_EQ(v.linear_damping[i], nominal.parameters().linear_damping.vec()[i]);
    EXPECT_EQ(v.quadratic_damping[i], nominal.parameters().quadratic_damping.vec()[i]);
  }
  EXPECT_EQ(v.inertia[0], v.mass - v.added_mass[0]);
  EXPECT_EQ(v.inertia[3], v.inertia_z - v.added_mass[3]);
  EXPECT_EQ(v.thruster_count, kThrusters);
}

TEST(PluginController, MovedControllerKeepsWorking) {
  PluginController a = PluginController::load(kFaulty, {}, polaris(), kPeriod);
  const SignalSample r = reference(Vec4::Zero(), Vec4::Zero(), Vec4::Zero());
  EXPECT_EQ(a.update(0.0, Vec4::Zero(), r).tau, Vec4(1, 2, 3, 4));
  PluginController b = std::move(a);
  EXPECT_EQ(b.update(0.0, Vec4::Zero(), r).tau, Vec4(2, 4, 6, 8));  // the same instance
  PluginController c = PluginController::load(kPd, {}, polaris(), kPeriod);
  c = std::move(b);  // destroys c's PD instance, closes its library
  EXPECT_EQ(c.update(0.0, Vec4::Zero(), r).tau, Vec4(3, 6, 9, 12));
}

// --- load errors --------------------------------------------------------------------------------

TEST(PluginController, MissingSymbolIsNamed) {
  const std::string message = load_error(kMissingUpdate, {});
  EXPECT_TRUE(contains(message, "plugin " + kMissingUpdate.string() + ": "));
  EXPECT_TRUE(contains(message, "missing symbol rovsmc_plugin_update"));
}

TEST(PluginController, WrongAbiVersionIsRefusedBeforeCreate) {
  // broken_plugin.c's create writes through NULL: the test would crash if it were called.
  const std::string message = load_error(kWrongAbi, {});
  EXPECT_TRUE(contains(message, kWrongAbi.string()));
  EXPECT_TRUE(contains(message, "ABI version 3, this rovsmc speaks 2"));
}

TEST(PluginController, VersionOneLibraryIsRefusedNamingBothNumbers) {
  // A library built against ABI 1 (inputs without the estimates): refused before create.
  const std::string message = load_error(kOldAbi, {});
  EXPECT_TRUE(contains(message, "plugin " + kOldAbi.string() + ": "));
  EXPECT_TRUE(contains(message, "ABI version 1, this rovsmc speaks 2 (rebuild the plugin"));
}

TEST(PluginController, ContinuousNeedsEvaluate) {
  // The PD example has no rovsmc_plugin_evaluate: sampled it loads, continuous it is refused.
  EXPECT_FALSE(PluginController::load(kPd, {}, polaris(), 0.01).continuous());
  try {
    (void)PluginController::load(kPd, {}, polaris(), 0.01, PluginUpdate::continuous);
    ADD_FAILURE() << "loaded";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "plugin " + kPd.string() +
                                       ": missing symbol "
                                       "rovsmc_plugin_evaluate"))
        << e.what();
    EXPECT_TRUE(contains(e.what(), "law.update continuous")) << e.what();
  }
}

TEST(PluginController, MissingFileIsNamed) {
  const fs::path missing = fs::path(testing::TempDir()) / "rovsmc_no_such_plugin.so";
  const std::string message = load_error(missing, {});
  EXPECT_TRUE(contains(message, "plugin " + fs::absolute(missing).string() + ": no such file"));
}

TEST(PluginController, DirectoryIsRefused) {
  const fs::path dir = kPd.parent_path();
  EXPECT_TRUE(
      contains(load_error(dir, {}), "plugin " + dir.string() + ": is a directory, not a shared"));
}

TEST(PluginController, RelativePathIsLoadedAsThatFileNotSearchedFor) {
  // A bare name (no slash) is the file in the current directory, never a library that
  // dlopen's search path happens to have under that name (libm.so.6 exists on the system).
  const std::string message = load_error("libm.so.6", {});
  EXPECT_TRUE(contains(message,
                       "plugin " + (fs::current_path() / "libm.so.6").string() + ": no such file"));
}

TEST(PluginController, FileThatIsNotALibraryGivesDlopensError) {
  const fs::path text = fs::path(testing::TempDir()) / "rovsmc_not_a_plugin.so";
  std::ofstream(text) << "not an ELF file\n";
  const std::string message = load_error(text, {});
  EXPECT_TRUE(contains(message, "plugin " + text.string() + ": cannot be loaded: "));
  EXPECT_TRUE(contains(message, text.string()));  // dlerror() names the file again
  fs::remove(text);
}

TEST(PluginController, CreateFailureCarriesThePluginsMessage) {
  const std::string short_kp = load_error(kPd, {{"kp", {1.0, 2.0, 3.0}}});
  EXPECT_TRUE(contains(short_kp, "plugin " + kPd.string() + ": rovsmc_plugin_create failed"));
  EXPECT_TRUE(contains(short_kp, "kp: wants one value or four [x, y, z, psi]"));
  EXPECT_TRUE(contains(load_error(kPd, {{"kd", {1.0, -2.0, 3.0, 4.0}}}),
                       "kd: every value must be finite and >= 0"));
  EXPECT_TRUE(contains(load_error(kPd, {{"kpp", {1.0}}}),
                       "unknown parameter kpp; allowed: kp, kd, velocity_filter_time_constant"));
  EXPECT_TRUE(contains(load_error(kPd, {{"velocity_filter_time_constant", {0.1, 0.2}}}),
                       "velocity_filter_time_constant: wants one value"));
}

TEST(PluginController, BadHostArgumentsAreRefused) {
  EXPECT_TRUE(
      contains(load_error(kPd, {}, 0.0), "the control period 0 s is not positive and finite"));
  EXPECT_TRUE(contains(load_error(kPd, {}, std::nan("")), "not positive and finite"));
  EXPECT_TRUE(contains(load_error(kPd, {{"kp", {}}}), "parameter kp has no value"));
  rovsmc_plugin_vehicle vehicle = polaris();
  vehicle.thruster_count = 13;
  try {
    PluginController::load(kPd, {}, vehicle, kPeriod);
    ADD_FAILURE() << "13 thrusters accepted";
  } catch (const PluginError& e) {
    EXPECT_TRUE(contains(e.what(), "the vehicle's thruster count 13 is not in 1..12"));
  }
}

// --- faults of an update ------------------------------------------------------------------------

TEST(PluginController, NonFiniteTauIsAFault) {
  PluginController faulty =
      PluginController::load(kFaulty, {{"nan_after", {2.0}}}, polaris(), kPeriod);
  const SignalSample r = reference(Vec4::Zero(), Vec4::Zero(), Vec4::Zero());
  EXPECT_TRUE(faulty.update(0.00, Vec4::Zero(), r).ok);
  EXPECT_TRUE(faulty.update(0.01, Vec4::Zero(), r).ok);
  const PluginResult third = faulty.update(0.02, Vec4::Zero(), r);
  EXPECT_FALSE(third.ok);
  EXPECT_EQ(third.fault, PluginFault::non_finite_tau);
  EXPECT_STREQ(plugin_fault_text(third.fault), "tau is not finite");
  EXPECT_EQ(third.tau, Vec4::Zero());  // never a NaN handed on
  faulty.reset();
  EXPECT_TRUE(faulty.update(0.0, Vec4::Zero(), r).ok);
}

TEST(PluginController, ErrorCodeIsAFaultWithThePluginsMessage) {
  PluginController faulty =
      PluginController::load(kFaulty, {{"fail_after", {1.0}}}, polaris(), kPeriod);
  const SignalSample r = reference(Vec4::Zero(), Vec4::Zero(), Vec4::Zero());
  const PluginResult first = faulty.update(0.0, Vec4::Zero(), r);
  EXPECT_TRUE(first.ok);
  EXPECT_STREQ(first.message, "");
  const PluginResult second = faulty.update(0.01, Vec4::Zero(), r);
  EXPECT_FALSE(second.ok);
  EXPECT_EQ(second.fault, PluginFault::update_failed);
  EXPECT_EQ(second.code, 7);
  EXPECT_STREQ(second.message, "failed at update 2");
}

TEST(PluginController, ThrustCommandsAreCheckedAgainstTheLayout) {
  const SignalSample r = reference(Vec4::Zero(), Vec4::Zero(), Vec4::Zero());
  PluginController five =
      PluginController::load(kFaulty, {{"thrust_count", {5.0}}}, polaris(), kPeriod);
  const PluginResult commanded = five.update(0.0, Vec4::Zero(), r);
  ASSERT_TRUE(commanded.ok);
  EXPECT_EQ(commanded.thrust_count, 5);
  EXPECT_EQ(commanded.tau, Vec4::Zero());  // ignored when the plugin commands the thrusters
  for (int i = 0; i < kMaxThrusters; ++i) EXPECT_EQ(commanded.thrust[i], i < 5 ? 1.5 : 0.0);

  PluginController four =
      PluginController::load(kFaulty, {{"thrust_count", {4.0}}}, polaris(), kPeriod);
  EXPECT_EQ(four.update(0.0, Vec4::Zero(), r).fault, PluginFault::bad_thrust_count);

  PluginController inf = PluginController::load(
      kFaulty, {{"thrust_count", {5.0}}, {"nan_thrust", {1.0}}}, polaris(), kPeriod);
  const PluginResult bad = inf.update(0.0, Vec4::Zero(), r);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.fault, PluginFault::non_finite_thrust);
  EXPECT_EQ(bad.thrust_count, 0);
  EXPECT_TRUE(bad.thrust.allFinite());
}

// --- --allow-plugin -----------------------------------------------------------------------------

TEST(PluginAllowed, SameFileByAnotherPathOrSymlinkOnly) {
  const fs::path dir =
      fs::path(testing::TempDir()) / ("rovsmc_plugin_allow_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  const fs::path link = dir / "link.so";
  fs::create_symlink(kPd, link);
  // A relative spelling of the real file with a detour through sub/..
  const fs::path detour =
      fs::relative(kPd.parent_path(), fs::current_path()) / "." / kPd.filename();

  const std::vector<fs::path> allowed{kPd};
  EXPECT_TRUE(plugin_allowed(kPd, allowed));
  EXPECT_TRUE(plugin_allowed(detour, allowed)) << detour;
  EXPECT_TRUE(plugin_allowed(link, allowed));
  EXPECT_TRUE(plugin_allowed(dir / "sub" / ".." / "link.so", allowed));
  EXPECT_TRUE(plugin_allowed(kPd, std::vector<fs::path>{link}));  // allowed through the link

  EXPECT_FALSE(plugin_allowed(kFaulty, allowed));
  EXPECT_FALSE(plugin_allowed(kPd, std::vector<fs::path>{}));
  EXPECT_FALSE(plugin_allowed(kPd, std::vector<fs::path>{kPd.parent_path()}));
  EXPECT_FALSE(plugin_allowed(dir / "sub" / kPd.filename(), allowed));  // same name, other dir
  EXPECT_FALSE(plugin_allowed("", allowed));
  fs::remove_all(dir);
}

TEST(PluginAllowed, RefusalSaysHowToAllow) {
  const std::string message =
      plugin_refusal_message("study.yaml:4:11: controllers.mine.plugin", kPd);
  EXPECT_TRUE(contains(message,
                       "study.yaml:4:11: controllers.mine.plugin: refusing to load the "
                       "plugin " +
                           kPd.string()));
  EXPECT_TRUE(contains(message, "loading a plugin runs its code"));
  EXPECT_TRUE(contains(message, "--allow-plugin " + fs::weakly_canonical(kPd).string()));
}

}  // namespace
}  // namespace rovsmc
