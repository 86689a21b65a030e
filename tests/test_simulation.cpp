// simulate()'s early stops: the fault check on every step (non-finite or runaway state) and
// the sink's stop request, which the CLI's signal handling relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "rovsmc/closed_loop.hpp"
#include "rovsmc/simulation.hpp"

namespace {

using rovsmc::ClosedLoop;
using rovsmc::ClosedLoopParameters;
using rovsmc::InitialConditions;
using rovsmc::LogRow;
using rovsmc::LogSink;
using rovsmc::SimulationResult;
using rovsmc::SimulationSettings;

SimulationSettings short_run() {
  SimulationSettings s;
  s.duration = 1.0;
  s.settling_time = 0.5;
  return s;
}

class CountingSink final : public LogSink {
 public:
  explicit CountingSink(int stop_after_rows = -1) : stop_after_(stop_after_rows) {}
  void write(const LogRow&) override { ++rows; }
  bool stop_requested() const override { return stop_after_ >= 0 && rows >= stop_after_; }
  int rows = 0;

 private:
  int stop_after_;
};

TEST(SimulationStop, NonFiniteStateIsAFaultAtTheFirstStep) {
  const ClosedLoop loop{ClosedLoopParameters{}};
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    InitialConditions initial;
    initial.nu[1] = bad;  // v
    CountingSink sink;
    const SimulationResult r = rovsmc::simulate(loop, initial, short_run(), &sink);
    EXPECT_FALSE(r.ok);
    EXPECT_FALSE(r.interrupted);
    EXPECT_DOUBLE_EQ(r.fault.time, 2e-4);
    EXPECT_FALSE(std::isfinite(r.fault.value)) << rovsmc::state_name(r.fault.state_index);
    EXPECT_EQ(sink.rows, 1);  // t = 0 was logged before the fault
  }
}

TEST(SimulationStop, RunawayBeyondTheLimitIsAFault) {
  const ClosedLoop loop{ClosedLoopParameters{}};
  SimulationSettings s = short_run();
  s.divergence_limit = 0.1;  // below |eta(0)| = 0.2
  const SimulationResult r = rovsmc::simulate(loop, InitialConditions{}, s);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(std::string(rovsmc::state_name(r.fault.state_index)), "eta.x");
  EXPECT_TRUE(std::isfinite(r.fault.value));
  EXPECT_GE(std::abs(r.fault.value), 0.1);
}

TEST(SimulationStop, StopRequestEndsTheRunAtTheNextPoll) {
  const ClosedLoop loop{ClosedLoopParameters{}};
  CountingSink sink(/*stop_after_rows=*/3);  // rows at steps 0, 5, 10 (log every 5 steps)
  const SimulationResult r = rovsmc::simulate(loop, InitialConditions{}, short_run(), &sink);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.interrupted);
  // The first poll after the request: step kStopPollSteps.
  EXPECT_DOUBLE_EQ(r.final_time, rovsmc::grid_time(rovsmc::kStopPollSteps, 2e-4));
  EXPECT_EQ(sink.rows, static_cast<int>((rovsmc::kStopPollSteps - 1) / 5 + 1));
  EXPECT_EQ(r.fault.state_index, -1);
}

TEST(SimulationStop, NoRequestRunsToTheEnd) {
  const ClosedLoop loop{ClosedLoopParameters{}};
  CountingSink sink;
  const SimulationResult r = rovsmc::simulate(loop, InitialConditions{}, short_run(), &sink);
  EXPECT_TRUE(r.ok);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(sink.rows, 1001);
}

}  // namespace

// The rule for an interval that is a whole number of steps (time_grid.hpp): the one the scenario
// reader, the sensor and the Plant apply, and the text their messages give.
TEST(WholeSteps, RuleAndItsTextAgree) {
  using rovsmc::kWholeStepsRule;
  using rovsmc::kWholeStepsTolerance;
  using rovsmc::whole_steps;
  const std::string text(kWholeStepsRule);
  const std::string prefix = "relative tolerance ";
  ASSERT_EQ(text.substr(0, prefix.size()), prefix);
  EXPECT_EQ(std::stod(text.substr(prefix.size())), kWholeStepsTolerance);
  EXPECT_TRUE(whole_steps(250000.0));
  EXPECT_TRUE(whole_steps(0.3 / 0.1));  // 2.9999999999999996
  EXPECT_TRUE(whole_steps(1000.0 * (1.0 + 0.9e-9)));
  EXPECT_FALSE(whole_steps(1000.0 * (1.0 + 1.1e-9)));
  EXPECT_FALSE(whole_steps(2.5));
  EXPECT_FALSE(whole_steps(std::nan("")));
  EXPECT_FALSE(whole_steps(std::numeric_limits<double>::infinity()));
}
