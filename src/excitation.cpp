// The excitation signals of excitation.hpp.
#include "rovsmc/excitation.hpp"

#include <cmath>
#include <numbers>

namespace rovsmc {

namespace {

// Taps of maximal-length Fibonacci registers of orders 3..12 (Xilinx XAPP052, Table 3), as the
// shifts n - tap of the bits XORed into the feedback; test_excitation.cpp checks that each
// register's period is 2^n - 1.
struct Taps {
  int count;
  std::array<int, 4> shift;
};
constexpr std::array<Taps, kMaxPrbsOrder + 1> kTaps{{
    {0, {}},
    {0, {}},
    {0, {}},
    {2, {0, 1}},         // 3: x^3 + x^2 + 1
    {2, {0, 1}},         // 4: 4, 3
    {2, {0, 2}},         // 5: 5, 3
    {2, {0, 1}},         // 6: 6, 5
    {2, {0, 1}},         // 7: 7, 6
    {4, {0, 2, 3, 4}},   // 8: 8, 6, 5, 4
    {2, {0, 4}},         // 9: 9, 5
    {2, {0, 3}},         // 10: 10, 7
    {2, {0, 2}},         // 11: 11, 9
    {4, {0, 6, 8, 11}},  // 12: 12, 6, 4, 1
}};

}  // namespace

int prbs_order(double low_hz, double high_hz) {
  const double bit_time = kPrbsBitBandwidth / high_hz;
  for (int n = kMinPrbsOrder; n <= kMaxPrbsOrder; ++n) {
    if (static_cast<double>((std::int64_t{1} << n) - 1) * bit_time * low_hz >= 1.0) return n;
  }
  return kMaxPrbsOrder + 1;
}

Excitation::Excitation(const ExcitationParameters& p) : parameters_(p) {
  if (p.signal == ExcitationSignal::prbs) {
    const int n = std::min(prbs_order(p.low_hz, p.high_hz), kMaxPrbsOrder);
    bit_time_ = kPrbsBitBandwidth / p.high_hz;
    period_bits_ = (std::int64_t{1} << n) - 1;
    const Taps& taps = kTaps[static_cast<std::size_t>(n)];
    std::uint32_t state =
        static_cast<std::uint32_t>(1 + p.seed % static_cast<std::uint64_t>(period_bits_));
    for (std::int64_t k = 0; k < period_bits_; ++k) {
      if (state & 1u) bits_[static_cast<std::size_t>(k / 64)] |= std::uint64_t{1} << (k % 64);
      std::uint32_t feedback = 0;
      for (int i = 0; i < taps.count; ++i)
        feedback ^= state >> taps.shift[static_cast<std::size_t>(i)];
      state = (state >> 1) | ((feedback & 1u) << (n - 1));
    }
  }
  if (p.signal == ExcitationSignal::multisine) {
    const int k_count = p.components;
    component_amplitude_ = p.amplitude / std::sqrt(static_cast<double>(k_count));
    for (int k = 0; k < k_count; ++k) {
      const double f =
          k_count == 1 ? p.low_hz : p.low_hz + (p.high_hz - p.low_hz) * k / (k_count - 1);
      omega_[static_cast<std::size_t>(k)] = 2.0 * std::numbers::pi * f;
      phase_[static_cast<std::size_t>(k)] = -std::numbers::pi * k * (k + 1) / k_count;
    }
  }
}

double Excitation::value(double t) const {
  const ExcitationParameters& p = parameters_;
  const double tau = t - p.start_time;
  if (!(tau >= 0.0 && tau < p.duration)) return 0.0;
  const double a = p.amplitude;
  switch (p.signal) {
    case ExcitationSignal::pulse:
      return a;
    case ExcitationSignal::doublet:
      return 2.0 * tau < p.duration ? a : -a;
    case ExcitationSignal::doublet_3211: {
      const double u = 7.0 * tau / p.duration;
      return u < 3.0 ? a : u < 5.0 ? -a : u < 6.0 ? a : -a;
    }
    case ExcitationSignal::chirp: {
      const double sweep = (p.high_hz - p.low_hz) / (2.0 * p.duration);
      return a * std::sin(2.0 * std::numbers::pi * (p.low_hz + sweep * tau) * tau);
    }
    case ExcitationSignal::prbs: {
      const std::int64_t k = static_cast<std::int64_t>(std::floor(tau / bit_time_)) % period_bits_;
      const bool bit = (bits_[static_cast<std::size_t>(k / 64)] >> (k % 64)) & 1u;
      return bit ? a : -a;
    }
    case ExcitationSignal::multisine: {
      double sum = 0.0;
      for (int k = 0; k < p.components; ++k) {
        sum += std::sin(omega_[static_cast<std::size_t>(k)] * tau +
                        phase_[static_cast<std::size_t>(k)]);
      }
      return component_amplitude_ * sum;
    }
  }
  return 0.0;
}

ExcitationSet::ExcitationSet(const std::array<ExcitationParameters, kMaxExcitations>& excitations,
                             int count)
    : count_(count) {
  for (int i = 0; i < count; ++i) {
    excitations_[static_cast<std::size_t>(i)] =
        Excitation(excitations[static_cast<std::size_t>(i)]);
  }
}

void ExcitationSet::add(double t, Vec4& tau, ThrustVector& thrust) const {
  for (int i = 0; i < count_; ++i) {
    const Excitation& e = excitations_[static_cast<std::size_t>(i)];
    const double v = e.value(t);
    const ExcitationParameters& p = e.parameters();
    if (p.thruster == 0) {
      tau[static_cast<int>(p.channel)] += v;
    } else if (p.thruster <= kMaxThrusters) {
      thrust[p.thruster - 1] += v;
    }
  }
}

}  // namespace rovsmc
