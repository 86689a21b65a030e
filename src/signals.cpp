#include "rovsmc/signals.hpp"

#include <bit>
#include <cstdint>
#include <numbers>

namespace rovsmc {

namespace {
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
}  // namespace

SineSignal::SineSignal(const SineParameters& p)
    : parameters_(p),
      omega_(p.frequency_hz * (2.0 * std::numbers::pi)),
      amplitude_omega_(p.amplitude.cwiseProduct(omega_)),
      minus_amplitude_omega2_((-p.amplitude).cwiseProduct(omega_).cwiseProduct(omega_)) {
  for (int i = 0; i < kDof; ++i) {
    same_angle_[i] = i;
    for (int j = 0; j < i; ++j) {
      if (same_bits(omega_[j], omega_[i]) && same_bits(p.phase[j], p.phase[i])) {
        same_angle_[i] = j;
        break;
      }
    }
  }
}

Vec4 SineSignal::value(double t) const {
  SinePhase p;  // the sines alone: value() reads no cosine
  for (int i = 0; i < kDof; ++i) {
    const int j = same_angle_[i];
    p.sine[i] = j == i ? std::sin(omega_[i] * t + parameters_.phase[i]) : p.sine[j];
  }
  return value(p);
}

SignalSample SineSignal::sample(double t) const {
  return sample(phase(t));
}

template <class Angle>
SinePhase SineSignal::evaluate(Angle angle) const {
  SinePhase out;
  for (int i = 0; i < kDof; ++i) {
    if (const int j = same_angle_[i]; j != i) {
      out.sine[i] = out.sine[j];
      out.cosine[i] = out.cosine[j];
    } else {
      const double a = angle(i);
      out.sine[i] = std::sin(a);
      out.cosine[i] = std::cos(a);
    }
  }
  return out;
}

SinePhase SineSignal::phase(double t) const {
  return evaluate([&](int i) { return omega_[i] * t + parameters_.phase[i]; });
}

SinePhase SineSignal::rotation(double delay) const {
  return evaluate([&](int i) { return omega_[i] * delay; });
}

}  // namespace rovsmc
