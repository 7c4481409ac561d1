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

/// Position of each lower-triangular entry of the Hessian, keyed by
/// (free point k, free point l <= k, coordinate a, coordinate b).
class HessianIndex {
 public:
  explicit HessianIndex(std::size_t control_points)
      : free_(control_points >= 7 ? control_points - 6 : 0) {
    offset_.assign(free_ * 4, -1);
    int e = 0;
    for (std::size_t k = 0; k < free_; ++k) {
      for (std::size_t d = 0; d <= 3 && d <= k; ++d) {
        const std::size_t l = k - d;
        offset_[k * 4 + d] = e;
        e += d == 0 ? 6 : 9;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) {
            if (d == 0 && b > a) continue;
            rows_.push_back(static_cast<int>(3 * k) + a);
            cols_.push_back(static_cast<int>(3 * l) + b);
          }
      }
    }
  }
  /// Adds `w * m` to the block of control points (i, j) (indices of all control
  /// points); blocks involving a fixed point are dropped.
  void add(std::vector<double>* values, std::size_t i, std::size_t j, const Eigen::Matrix3d& m) const {
    if (i < 3 || j < 3) return;
    std::size_t k = i - 3, l = j - 3;
    if (k >= free_ || l >= free_) return;
    Eigen::Matrix3d block = m;
    if (l > k) {
      std::swap(k, l);
      block.transposeInPlace();
    }
    const std::size_t d = k - l;
    if (d > 3) return;
    int e = offset_[k * 4 + d];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        if (d == 0 && b > a) continue;  // lower triangle only: each entry is stored once
        (*values)[static_cast<std::size_t>(e++)] += block(a, b);
      }
  }
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }

 private:
  std::size_t free_;
  std::vector<int> offset_;
  std::vector<int> rows_, cols_;
};

}  // namespace

void hessianStructure(std::size_t control_points, std::vector<int>* rows, std::vector<int>* cols) {
  const HessianIndex index(control_points);
  *rows = index.rows();
  *cols = index.cols();
}

std::vector<double> lagrangianHessian(const SplineObjective& f, const double* x, double sigma,
                                      const double* lambda, const ConstraintLayout& layout,
                                      bool with_feasibility) {
  const HessianIndex index(f.numControlPoints());
  std::vector<double> values(index.rows().size(), 0.0);
  const PointList q = f.controlPoints(x);
  const std::size_t n = q.size();
  const double dt = f.knotInterval(), dt2 = dt * dt;
  const ObjectiveWeights& w = f.weights();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  // Adds coefficient c_a c_b * scale * M to every block (i + a, i + b) of a stencil.
  const auto stencil = [&](std::size_t i, const std::vector<double>& c, const Eigen::Matrix3d& M) {
    for (std::size_t a = 0; a < c.size(); ++a)
      for (std::size_t b = 0; b <= a; ++b) {
        const Eigen::Matrix3d block = c[a] * c[b] * M;
        index.add(&values, i + a, i + b, block);
      }
  };
  // Smoothness: 2 lambda_s c c^T per third difference.
  for (std::size_t i = 0; i + 3 < n; ++i) stencil(i, {-1, 3, -3, 1}, sigma * 2.0 * w.lambda_s * I);
  // Obstacles, Gauss-Newton.
  if (w.lambda_o > 0.0) {
    std::vector<double> phi;
    PointList dphi;
    f.obstacleTerms(x, &phi, &dphi);
    for (std::size_t k = 0; k < phi.size(); ++k) {
      if (phi[k] <= 1e-12) continue;
      index.add(&values, k + 3, k + 3, sigma * w.lambda_o * dphi[k] * dphi[k].transpose() / (2.0 * phi[k]));
    }
  }
  // Feasibility penalties lambda_f e^2, e = |u|^2 - u_max^2 > 0, u = sum_a c_a q_{i+a} / s.
  const auto penalty = [&](std::size_t i, const std::vector<double>& c, double s, double umax) {
    Vec3 u = Vec3::Zero();
    for (std::size_t a = 0; a < c.size(); ++a) u += c[a] * q[i + a];
    u /= s;
    const double e = u.squaredNorm() - umax * umax;
    if (e <= 0.0) return;
    // Hess of e^2 = 2 grad e grad e^T + 2 e Hess e; grad_{q_{i+a}} e = 2 c_a u / s.
    const Eigen::Matrix3d outer = (2.0 * u / s) * (2.0 * u / s).transpose();
    stencil(i, c, sigma * w.lambda_f * (2.0 * outer + 2.0 * e * 2.0 / (s * s) * I));
  };
  if (with_feasibility && w.lambda_f > 0.0) {
    for (std::size_t i = 0; i + 1 < n; ++i) penalty(i, {-1, 1}, dt, f.vehicle().max_vel);
    for (std::size_t i = 0; i + 2 < n; ++i) penalty(i, {1, -2, 1}, dt2, f.vehicle().max_acc);
  }
  // Workspace penalty lambda_b * excursion^2: 2 lambda_b on each coordinate outside the box.
  if (with_feasibility && f.bounds() && w.lambda_b > 0.0) {
    const Box3& box = *f.bounds();
    for (std::size_t i = 3; i + 3 < n; ++i) {
      Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 3; ++k)
        if (q[i][k] < box.min()[k] || q[i][k] > box.max()[k]) D(k, k) = sigma * 2.0 * w.lambda_b;
      if (!D.isZero()) index.add(&values, i, i, D);
    }
  }
  // Constraints: Hess |u|^2 = 2 c c^T / s^2 (x) I.
  std::size_t j = 0;
  for (auto i : layout.velocity) stencil(i, {-1, 1}, lambda[j++] * 2.0 / dt2 * I);
  for (auto i : layout.acceleration) stencil(i, {1, -2, 1}, lambda[j++] * 2.0 / (dt2 * dt2) * I);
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
    hessianStructure(objective.numControlPoints(), &rows, &cols);
    hrows_.assign(rows.begin(), rows.end());
    hcols_.assign(cols.begin(), cols.end());
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index nele, Index* iRow, Index* jCol, Number* values) override {
    if (!values) {
      std::copy(hrows_.begin(), hrows_.begin() + nele, iRow);
      std::copy(hcols_.begin(), hcols_.begin() + nele, jCol);
      return true;
    }
    const auto h = lagrangianHessian(f_, x, obj_factor, lambda, layout_, true);
    std::copy(h.begin(), h.begin() + nele, values);
    return true;
  }

  const std::vector<double>& solution() const { return x_; }
  int iterations() const { return iterations_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(f_.numVariables());
    m = static_cast<Index>(layout_.size());
    nnz_jac_g = static_cast<Index>(rows_.size());
    nnz_h_lag = static_cast<Index>(hrows_.size());
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    // 1e19 is Ipopt's "no bound" (nlp_lower/upper_bound_inf).
    const auto& box = f_.bounds();
    for (Index i = 0; i < n; ++i) {
      const int k = static_cast<int>(i % 3);
      x_l[i] = box ? box->min()[k] : -1e19;
      x_u[i] = box ? box->max()[k] : 1e19;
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
  std::vector<Index> hrows_, hcols_;
  int iterations_ = 0;
};

}  // namespace

namespace {
/// ipopt: each parameter stated once (param_table.hpp).
const ParamTable<IpoptConfig>& table() {
  static const ParamTable<IpoptConfig> built = [] {
    ParamTable<IpoptConfig> t;
    includeCommon(t)
        .number("tol", &IpoptConfig::tol, 1e-12, 1.0, "",
                "Ipopt's convergence tolerance (scaled NLP error)")
        .number("acceptable_tol", &IpoptConfig::acceptable_tol, 1e-12, 1e6, "",
                "Ipopt stops early at this tolerance after 15 acceptable iterations");
    return t;
  }();
  return built;
}
}  // namespace

ParamSchema IpoptOptimizer::schema() { return table().schema(); }

IpoptOptimizer::IpoptOptimizer(const ParamSet& p, const PluginContext& context)
    : config_(table().read(p)), vehicle_(context.vehicle) {}

OptimizeResult IpoptOptimizer::optimize(const MapQueries& map, const BSplineTrajectory& initial,
                                        const OptimizeRequest& request) {
  const ObjectiveWeights w = scaled(config_.weights, request);
  return optimizeWith(initial, w, distanceFieldTerm(map, w.d_opt), request.deadline,
                      request.workspace);
}

OptimizeResult IpoptOptimizer::optimizeWith(const BSplineTrajectory& initial,
                                            const ObjectiveWeights& weights, ObstacleTerm obstacle,
                                            const Deadline& deadline,
                                            const std::optional<Box3>& workspace) {
  if (auto trivial = withoutFreeControlPoints(initial)) return *trivial;
  const Stopwatch sw;
  OptimizeResult result;
  result.trajectory = initial;
  const SplineObjective objective(initial, weights, vehicle_, std::move(obstacle), workspace);
  {
    const auto x0 = objective.initialVariables();
    objective.evaluate(x0.data(), nullptr, &result.initial_cost);
  }
  Ipopt::SmartPtr<SplineNlp> nlp = new SplineNlp(objective, vehicle_, deadline);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto options = app->Options();
  options->SetIntegerValue("print_level", 0);
  options->SetStringValue("sb", "yes");  // no banner
  options->SetStringValue("mu_strategy", "adaptive");
  options->SetNumericValue("tol", config_.tol);
  options->SetNumericValue("acceptable_tol", config_.acceptable_tol);
  options->SetIntegerValue("max_iter", config_.max_iterations);
  if (deadline.hasEndTime())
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
