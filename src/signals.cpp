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
    : parameters_(p), omega_(p.frequency_hz * (2.0 * std::numbers::pi)) {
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
  Vec4 sine = Vec4::Zero();
  for (int i = 0; i < kDof; ++i) {
    sine[i] =
        same_angle_[i] == i ? std::sin(omega_[i] * t + parameters_.phase[i]) : sine[same_angle_[i]];
  }
  Vec4 out;
  for (int i = 0; i < kDof; ++i) {
    out[i] = parameters_.offset[i] + parameters_.amplitude[i] * sine[i];
  }
  return out;
}

SignalSample SineSignal::sample(double t) const {
  Vec4 sine = Vec4::Zero();
  Vec4 cosine = Vec4::Zero();
  for (int i = 0; i < kDof; ++i) {
    if (const int j = same_angle_[i]; j != i) {
      sine[i] = sine[j];
      cosine[i] = cosine[j];
    } else {
      const double angle = omega_[i] * t + parameters_.phase[i];
      sine[i] = std::sin(angle);
      cosine[i] = std::cos(angle);
    }
  }
  SignalSample out;
  for (int i = 0; i < kDof; ++i) {
    const double s = sine[i];
    const double c = cosine[i];
    const double a = parameters_.amplitude[i];
    const double w = omega_[i];
    out.value[i] = parameters_.offset[i] + a * s;
    out.rate[i] = a * w * c;
    out.acceleration[i] = -a * w * w * s;
  }
  return out;
}

}  // namespace rovsmc
