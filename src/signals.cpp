#include "rovsmc/signals.hpp"

#include <numbers>

namespace rovsmc {

SineSignal::SineSignal(const SineParameters& p)
    : parameters_(p), omega_(p.frequency_hz * (2.0 * std::numbers::pi)) {}

Vec4 SineSignal::value(double t) const {
  Vec4 out;
  for (int i = 0; i < kDof; ++i) {
    out[i] = parameters_.offset[i] +
             parameters_.amplitude[i] * std::sin(omega_[i] * t + parameters_.phase[i]);
  }
  return out;
}

SignalSample SineSignal::sample(double t) const {
  SignalSample out;
  for (int i = 0; i < kDof; ++i) {
    const double angle = omega_[i] * t + parameters_.phase[i];
    const double s = std::sin(angle);
    const double c = std::cos(angle);
    const double a = parameters_.amplitude[i];
    const double w = omega_[i];
    out.value[i] = parameters_.offset[i] + a * s;
    out.rate[i] = a * w * c;
    out.acceleration[i] = -a * w * w * s;
  }
  return out;
}

}  // namespace rovsmc
