// Time re-parameterisation that keeps a trajectory's start state (issue 22, "no replan fails on
// a margin").
//
// A replan starts from the state being flown, so a uniform stretch of time (what a plan from
// rest may use) would change its start velocity and make the command jump. A warp s(t) does
// not: the trajectory is played as base(s(t)), with the rate
//
//   s'(t) = 1 - (1 - 1/ratio) S(t / ramp),   S(u) = 3u^2 - 2u^3 on [0, 1], 1 beyond,
//
// so s(0) = 0, s'(0) = 1 and s''(0) = 0: position, velocity and acceleration at the start are
// the base's, and after `ramp` the trajectory runs 1/ratio as fast (speeds / ratio,
// accelerations / ratio^2). The path is the same point set, so what it clears does not change.
// During the ramp the warp adds v s'' to the acceleration; retimeKeepingStart() picks the
// ratio and ramp by sampling. The end state's velocity and acceleration are divided by ratio and
// ratio^2: a trajectory that ends at rest still does.
#pragma once

#include <memory>
#include <optional>

#include "poiplan/trajectory.hpp"

namespace poiplan {

/// `base` sampled at s(t), as a sample at t of base(s(t)), given the warp's rate s'(t) = ds and
/// its derivatives dds, ddds (the chain rule up to jerk).
TrajectorySample warpedSample(const TrajectorySample& base, double t, double ds, double dds,
                              double ddds);

class WarpedTrajectory final : public Trajectory {
 public:
  /// ratio >= 1, ramp > 0 [s of the new time]; the ramp is shortened to fit the base.
  WarpedTrajectory(std::shared_ptr<const Trajectory> base, double ratio, double ramp);
  double duration() const override { return duration_; }
  TrajectorySample sample(double t) const override;
  double ratio() const { return ratio_; }
  double ramp() const { return ramp_; }
  const Trajectory& base() const { return *base_; }

 private:
  /// s(t) and its derivatives.
  void warp(double t, double* s, double* ds, double* dds, double* ddds) const;
  std::shared_ptr<const Trajectory> base_;
  double ratio_, ramp_, c_, duration_;
};

/// The mildest warp of `base` (the smallest ratio, then the longest ramp, from a short list)
/// whose samples every 0.01 s keep |v| <= max_vel and |a| <= max_acc; nothing when none does
/// (a violation within the first tenth of a second, or one a ratio of 1.5 does not remove).
std::optional<WarpedTrajectory> retimeKeepingStart(std::shared_ptr<const Trajectory> base,
                                                   double max_vel, double max_acc);

}  // namespace poiplan
