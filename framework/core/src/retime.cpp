#include "poiplan/retime.hpp"

#include <algorithm>
#include <cmath>

namespace poiplan {

namespace {
constexpr double kCheckStep = 0.01;  // [s]
constexpr double kMaxRatio = 1.5;
}  // namespace

WarpedTrajectory::WarpedTrajectory(std::shared_ptr<const Trajectory> base, double ratio,
                                   double ramp)
    : base_(std::move(base)), ratio_(std::max(1.0, ratio)) {
  const double T = base_->duration();
  c_ = 1.0 - 1.0 / ratio_;
  // s(ramp) = ramp (1 - c / 2) must not pass the base's end.
  ramp_ = std::clamp(ramp, 1e-6, std::max(1e-6, T / (1.0 - 0.5 * c_)));
  // Beyond the ramp s(t) = (1 - c) t + c ramp / 2.
  duration_ = (T - 0.5 * c_ * ramp_) / (1.0 - c_);
}

void WarpedTrajectory::warp(double t, double* s, double* ds, double* dds, double* ddds) const {
  if (t >= ramp_) {
    *s = (1.0 - c_) * t + 0.5 * c_ * ramp_;
    *ds = 1.0 - c_;
    *dds = *ddds = 0.0;
    return;
  }
  const double u = t / ramp_;
  *s = t - c_ * ramp_ * (u * u * u - 0.5 * u * u * u * u);
  *ds = 1.0 - c_ * (3.0 * u * u - 2.0 * u * u * u);
  *dds = -c_ * (6.0 * u - 6.0 * u * u) / ramp_;
  *ddds = -c_ * (6.0 - 12.0 * u) / (ramp_ * ramp_);
}

TrajectorySample warpedSample(const TrajectorySample& b, double t, double ds, double dds,
                              double ddds) {
  TrajectorySample out;
  out.t = t;
  out.p = b.p;
  out.v = b.v * ds;
  out.a = b.a * (ds * ds) + b.v * dds;
  out.j = b.j * (ds * ds * ds) + b.a * (3.0 * ds * dds) + b.v * ddds;
  return out;
}

TrajectorySample WarpedTrajectory::sample(double t) const {
  t = std::clamp(t, 0.0, duration_);
  double s, ds, dds, ddds;
  warp(t, &s, &ds, &dds, &ddds);
  return warpedSample(base_->sample(std::min(s, base_->duration())), t, ds, dds, ddds);
}

std::optional<WarpedTrajectory> retimeKeepingStart(std::shared_ptr<const Trajectory> base,
                                                   double max_vel, double max_acc) {
  if (!base || base->empty()) return std::nullopt;
  double peak = 1.0;
  for (const TrajectorySample& x : base->sampleEvery(kCheckStep))
    peak = std::max({peak, x.v.norm() / max_vel, std::sqrt(x.a.norm() / max_acc)});
  const auto within = [&](const Trajectory& t) {
    for (const TrajectorySample& x : t.sampleEvery(kCheckStep))
      if (x.v.norm() > max_vel || x.a.norm() > max_acc) return false;
    return true;
  };
  const double T = base->duration();
  for (double ratio = peak * 1.002; ratio <= kMaxRatio; ratio *= 1.02) {
    for (const double ramp : {1.0, 0.6, 0.35, 0.2, 0.1}) {
      if (ramp > 0.5 * T) continue;
      WarpedTrajectory w(base, ratio, ramp);
      if (within(w)) return w;
    }
  }
  return std::nullopt;
}

}  // namespace poiplan
