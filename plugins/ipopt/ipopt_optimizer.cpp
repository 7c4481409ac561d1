#include "ipopt_optimizer.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <limits>

#include "poiplan/deadline.hpp"
#include "poiplan/error.hpp"

namespace poiplan::optim {

ConstraintLayout ConstraintLayout::of(std::size_t n) {
  // Free control points are 3..n-4; a constraint is kept when it touches one.
  ConstraintLayout l;
  if (n < 7) return l;
  for (std::size_t i = 2; i + 4 <= n; ++i) l.velocity.push_back(i);
  for (std::size_t i = 1; i + 4 <= n; ++i) l.acceleration.push_back(i);
  return l;
}

std::vector<double> constraintValues(const PointList& q, double dt, const ConstraintLayout& l) {
  std::vector<double> g;
  g.reserve(l.size());
  for (auto i : l.velocity) g.push_back(((q[i + 1] - q[i]) / dt).squaredNorm());
  for (auto i : l.acceleration) g.push_back(((q[i + 2] - 2.0 * q[i + 1] + q[i]) / (dt * dt)).squaredNorm());
  return g;
}

namespace {
bool isFreePoint(std::size_t k, std::size_t n) { return k >= 3 && k + 3 < n; }
}  // namespace

void constraintJacobianStructure(const ConstraintLayout& layout, std::size_t n,
                                 std::vector<int>* rows, std::vector<int>* cols) {
  rows->clear();
  cols->clear();
  const auto addEntries = [&](int row, std::size_t first, std::size_t count) {
    for (std::size_t k = first; k < first + count; ++k) {
      if (!isFreePoint(k, n)) continue;
      for (int d = 0; d < 3; ++d) {
        rows->push_back(row);
        cols->push_back(static_cast<int>(3 * (k - 3)) + d);
      }
    }
  };
  int row = 0;
  for (auto i : layout.velocity) addEntries(row++, i, 2);
  for (auto i : layout.acceleration) addEntries(row++, i, 3);
}

std::vector<double> constraintJacobianValues(const PointList& q, double dt,
                                             const ConstraintLayout& layout) {
  std::vector<double> values;
  const std::size_t n = q.size();
  const auto put = [&](std::size_t k, const Vec3& d) {
    if (!isFreePoint(k, n)) return;
    for (int c = 0; c < 3; ++c) values.push_back(d[c]);
  };
  for (auto i : layout.velocity) {
    const Vec3 v = (q[i + 1] - q[i]) / dt;  // d|v|^2/dq_{i+1} = 2 v / dt
    put(i, -2.0 * v / dt);
    put(i + 1, 2.0 * v / dt);
  }
  const double dt2 = dt * dt;
  for (auto i : layout.acceleration) {
    const Vec3 a = (q[i + 2] - 2.0 * q[i + 1] + q[i]) / dt2;
    put(i, 2.0 * a / dt2);
    put(i + 1, -4.0 * a / dt2);
    put(i + 2, 2.0 * a / dt2);
  }
  return values;
}

namespace {

using Ipopt::Index;
using Ipopt::Number;

class SplineNlp final : public Ipopt::TNLP {
 public:
  SplineNlp(const SplineObjective& objective, const Vehicle& vehicle, const Deadline& deadline)
      : f_(objective), vehicle_(vehicle), deadline_(deadline),
        layout_(ConstraintLayout::of(objective.numControlPoints())),
        x_(objective.initialVariables()), dt_(objective.knotInterval()) {
    std::vector<int> rows, cols;
    constraintJacobianStructure(layout_, objective.numControlPoints(), &rows, &cols);
    rows_.assign(rows.begin(), rows.end());
    cols_.assign(cols.begin(), cols.end());
  }

  const std::vector<double>& solution() const { return x_; }
  int iterations() const { return iterations_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(f_.numVariables());
    m = static_cast<Index>(layout_.size());
    nnz_jac_g = static_cast<Index>(rows_.size());
    nnz_h_lag = 0;  // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -1e19;
      x_u[i] = 1e19;
    }
    const std::size_t nv = layout_.velocity.size();
    for (Index j = 0; j < m; ++j) {
      g_l[j] = -1e19;
      g_u[j] = static_cast<std::size_t>(j) < nv ? vehicle_.max_vel * vehicle_.max_vel
                                                : vehicle_.max_acc * vehicle_.max_acc;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) std::copy(x_.begin(), x_.begin() + n, x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& obj) override {
    obj = f_.evaluate(x, nullptr, nullptr, true);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    f_.evaluate(x, grad, nullptr, true);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const auto values = constraintValues(f_.controlPoints(x), dt_, layout_);
    std::copy(values.begin(), values.begin() + m, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      std::copy(rows_.begin(), rows_.begin() + nele, iRow);
      std::copy(cols_.begin(), cols_.begin() + nele, jCol);
      return true;
    }
    const auto v = constraintJacobianValues(f_.controlPoints(x), dt_, layout_);
    std::copy(v.begin(), v.begin() + nele, values);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    return !deadline_.expired();  // false asks Ipopt to stop
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
  }

 private:
  const SplineObjective& f_;
  Vehicle vehicle_;
  Deadline deadline_;
  ConstraintLayout layout_;
  std::vector<double> x_;
  double dt_;
  std::vector<Index> rows_, cols_;
  int iterations_ = 0;
};

}  // namespace

ParamSchema IpoptOptimizer::schema() {
  ParamSchema s;
  addCommonParams(s)
      .addDouble("tol", 1e-3, 1e-12, 1.0, "", "Ipopt's convergence tolerance (scaled NLP error)")
      .addDouble("acceptable_tol", 1e-2, 1e-12, 1e6, "",
                 "Ipopt stops early at this tolerance after 15 acceptable iterations");
  return s;
}

IpoptOptimizer::IpoptOptimizer(const ParamSet& p, const PluginContext& context)
    : vehicle_(context.vehicle) {
  config_.weights = weightsFrom(p);
  config_.max_iterations = static_cast<int>(p.getInt("max_iterations"));
  config_.tol = p.getDouble("tol");
  config_.acceptable_tol = p.getDouble("acceptable_tol");
}

OptimizeResult IpoptOptimizer::optimize(const Map& map, const BSplineTrajectory& initial,
                                        const OptimizeRequest& request) {
  const ObjectiveWeights w = scaled(config_.weights, request);
  return optimizeWith(initial, w, distanceFieldTerm(map, w.d_opt), request.deadline);
}

OptimizeResult IpoptOptimizer::optimizeWith(const BSplineTrajectory& initial,
                                            const ObjectiveWeights& weights, ObstacleTerm obstacle,
                                            const Deadline& deadline) {
  const Stopwatch sw;
  OptimizeResult result;
  result.trajectory = initial;
  if (initial.controlPoints().size() < 7) {
    result.status = OptimizeStatus::kConverged;
    result.stop_reason = "no free control point (trajectory too short)";
    return result;
  }
  const SplineObjective objective(initial, weights, vehicle_, std::move(obstacle));
  {
    const auto x0 = objective.initialVariables();
    objective.evaluate(x0.data(), nullptr, &result.initial_cost);
  }
  Ipopt::SmartPtr<SplineNlp> nlp = new SplineNlp(objective, vehicle_, deadline);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto options = app->Options();
  options->SetIntegerValue("print_level", 0);
  options->SetStringValue("sb", "yes");  // no banner
  options->SetStringValue("hessian_approximation", "limited-memory");
  options->SetStringValue("mu_strategy", "adaptive");
  options->SetNumericValue("tol", config_.tol);
  options->SetNumericValue("acceptable_tol", config_.acceptable_tol);
  options->SetIntegerValue("max_iter", config_.max_iterations);
  if (!deadline.unlimited())
    options->SetNumericValue("max_cpu_time", std::max(1e-3, deadline.remainingMs() / 1000.0));
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.status = OptimizeStatus::kFailed;
    result.stop_reason = "Ipopt failed to initialise";
    return result;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  switch (status) {
    case Ipopt::Solve_Succeeded: result.status = OptimizeStatus::kConverged; result.stop_reason = "solve succeeded"; break;
    case Ipopt::Solved_To_Acceptable_Level: result.status = OptimizeStatus::kConverged; result.stop_reason = "solved to acceptable level"; break;
    case Ipopt::Maximum_Iterations_Exceeded: result.status = OptimizeStatus::kMaxIterations; result.stop_reason = "maximum iterations"; break;
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::User_Requested_Stop: result.status = OptimizeStatus::kBudgetExceeded; result.stop_reason = "time budget reached"; break;
    default: result.status = OptimizeStatus::kFailed; result.stop_reason = "Ipopt status " + std::to_string(int(status)); break;
  }
  const auto& x = nlp->solution();
  result.trajectory = objective.trajectory(x.data());
  objective.evaluate(x.data(), nullptr, &result.final_cost);
  result.iterations = nlp->iterations();
  result.time_ms = sw.elapsedMs();
  return result;
}

}  // namespace poiplan::optim
