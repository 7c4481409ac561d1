// A third-party optimizer: moves every interior control point a fraction of
// the way towards the mean of its neighbours (Laplacian smoothing).
#include <poiplan/plugin.hpp>

namespace {

class LaplacianSmoother final : public poiplan::Optimizer {
 public:
  LaplacianSmoother(const poiplan::ParamSet& p, const poiplan::PluginContext&)
      : step_(p.getDouble("step")), iterations_(static_cast<int>(p.getInt("iterations"))) {}

  poiplan::OptimizeResult optimize(const poiplan::MapQueries&, const poiplan::BSplineTrajectory& initial,
                                   const poiplan::OptimizeRequest& request) override {
    poiplan::OptimizeResult r;
    r.trajectory = initial;
    auto& q = r.trajectory.mutableControlPoints();
    r.status = poiplan::OptimizeStatus::kMaxIterations;
    r.stop_reason = "fixed iteration count";
    for (; r.iterations < iterations_; ++r.iterations) {
      if (request.deadline.expired()) {
        // A result cut short says so (the Optimizer contract).
        r.status = poiplan::OptimizeStatus::kBudgetExceeded;
        r.stop_reason = "deadline expired";
        break;
      }
      for (std::size_t i = 3; i + 3 < q.size(); ++i) q[i] += step_ * (0.5 * (q[i - 1] + q[i + 1]) - q[i]);
    }
    return r;
  }

 private:
  double step_;
  int iterations_;
};

}  // namespace

POIPLAN_PLUGINS(poiplan::makeOptimizerPlugin<LaplacianSmoother>(
    "example_smoother", "1.0.0", "Laplacian smoothing of control points (out-of-tree example)",
    poiplan::ParamSchema()
        .addDouble("step", 0.3, 0.0, 1.0, "", "fraction of the way to the neighbours' mean")
        .addInt("iterations", 10, 1, 1000, "", "smoothing sweeps")))
