// Ipopt adapter: the only translation unit that includes Ipopt.
#include "colloco/nlp/ipopt_solver.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <time.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "ipopt_clock.hpp"
#include "ipopt_linear_solver.hpp"

namespace colloco {
namespace {

using Clock = std::chrono::steady_clock;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double maxViolation(const SparseNlp& nlp, const std::vector<double>& x, const double* g,
                    const std::vector<double>& xl, const std::vector<double>& xu,
                    const std::vector<double>& gl, const std::vector<double>& gu) {
  double v = 0.0;
  for (size_t i = 0; i < x.size(); ++i) v = std::max({v, xl[i] - x[i], x[i] - xu[i]});
  for (int i = 0; i < nlp.numConstraints(); ++i) v = std::max({v, gl[i] - g[i], g[i] - gu[i]});
  return v;
}

// Wraps a SparseNlp as an Ipopt TNLP; records the last iterate in finalize_solution.
class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(SparseNlp& nlp, const SolverOptions& options, bool exactHessian, SolveReport& report)
      : nlp_(nlp), options_(options), exactHessian_(exactHessian), report_(report) {
    const int n = nlp.numVariables(), m = nlp.numConstraints();
    xl_.resize(n);
    xu_.resize(n);
    gl_.resize(m);
    gu_.resize(m);
    nlp.bounds(xl_.data(), xu_.data(), gl_.data(), gu_.data());
    // Ipopt reads |bound| >= 1e19 (also +-inf) as no bound
    start_ = Clock::now();
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = nlp_.numVariables();
    m = nlp_.numConstraints();
    nnz_jac_g = nlp_.jacobianNonZeros();
    nnz_h_lag = exactHessian_ ? nlp_.hessianNonZeros() : 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    std::copy(xl_.begin(), xl_.begin() + n, x_l);
    std::copy(xu_.begin(), xu_.begin() + n, x_u);
    std::copy(gl_.begin(), gl_.begin() + m, g_l);
    std::copy(gu_.begin(), gu_.begin() + m, g_u);
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    if (init_x) nlp_.initialPoint(x);
    if (!init_z && !init_lambda) return true;
    std::vector<double> zl(n, 1.0), zu(n, 1.0), lam(m, 0.0);  // Ipopt's cold values
    if (nlp_.initialMultipliers(zl.data(), zu.data(), lam.data())) report_.warmStarted = true;
    if (init_z) {
      std::copy(zl.begin(), zl.end(), z_L);
      std::copy(zu.begin(), zu.end(), z_U);
    }
    if (init_lambda) std::copy(lam.begin(), lam.end(), lambda);
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj) override {
    return nlp_.objective(x, new_x, obj);
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad) override {
    return nlp_.gradient(x, new_x, grad);
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index,
              Ipopt::Number* g) override {
    return nlp_.constraints(x, new_x, g);
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      nlp_.jacobianStructure(iRow, jCol);
      return true;
    }
    return nlp_.jacobianValues(x, new_x, values);
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index, const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index,
              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (!exactHessian_) return false;
    if (values == nullptr) {
      nlp_.hessianStructure(iRow, jCol);
      return true;
    }
    return nlp_.hessianValues(x, new_x, obj_factor, lambda, new_lambda, values);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    report_.iterations = iter;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (elapsed > options_.maxWallSeconds) {
      wallTimeExceeded_ = true;
      return false;
    }
    if (!options_.iterationCallback) return true;
    IterationInfo info;
    info.iteration = iter;
    info.objective = obj_value;
    info.primalInfeasibility = inf_pr;
    info.dualInfeasibility = inf_du;
    info.elapsedSeconds = elapsed;
    return options_.iterationCallback(info);
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    report_.x.assign(x, x + n);
    if (lambda) report_.multipliers.assign(lambda, lambda + m);
    if (z_L) report_.lowerBoundMultipliers.assign(z_L, z_L + n);
    if (z_U) report_.upperBoundMultipliers.assign(z_U, z_U + n);
    report_.objective = obj_value;
    report_.constraintViolation = maxViolation(nlp_, report_.x, g, xl_, xu_, gl_, gu_);
    finalized_ = true;
  }

  bool finalized() const { return finalized_; }
  bool wallTimeExceeded() const { return wallTimeExceeded_; }

 private:
  SparseNlp& nlp_;
  const SolverOptions& options_;
  bool exactHessian_;
  SolveReport& report_;
  std::vector<double> xl_, xu_, gl_, gu_;
  Clock::time_point start_;
  bool finalized_ = false;
  bool wallTimeExceeded_ = false;
};

const char* statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "optimal";
    case Ipopt::Solved_To_Acceptable_Level:
      return "acceptable";
    case Ipopt::Infeasible_Problem_Detected:
      return "infeasible";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search_direction_too_small";
    case Ipopt::Diverging_Iterates:
      return "diverging";
    case Ipopt::User_Requested_Stop:
      return "user_stop";
    case Ipopt::Feasible_Point_Found:
      return "feasible_point_found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "max_iterations";
    case Ipopt::Restoration_Failed:
      return "restoration_failed";
    case Ipopt::Error_In_Step_Computation:
      return "error_in_step";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "max_cpu_time";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "not_enough_degrees_of_freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "invalid_problem";
    case Ipopt::Invalid_Option:
      return "invalid_option";
    case Ipopt::Invalid_Number_Detected:
      return "invalid_number";
    default:
      return "error";
  }
}

}  // namespace

void keepFreedMemoryForReuse() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // serve blocks up to 256 MB from the heap, not mmap
  mallopt(M_TRIM_THRESHOLD, 512 << 20);  // give memory back only above 512 MB free at the top
  mallopt(M_TOP_PAD, 16 << 20);          // grow the heap in 16 MB steps
#endif
}

std::string setIpoptOptionFromText(SolverOptions& options, const std::string& name,
                                   const std::string& value) {
  // one application, only for its table of registered options
  static const Ipopt::SmartPtr<Ipopt::IpoptApplication> registry = IpoptApplicationFactory();
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option =
      registry->RegOptions()->GetOption(name);
  if (!IsValid(option)) return "unknown Ipopt option '" + name + "'";
  try {
    switch (option->Type()) {
      case Ipopt::OT_Number: {
        size_t used = 0;
        const double x = std::stod(value, &used);
        if (used != value.size()) throw std::invalid_argument(value);
        if (!option->IsValidNumberSetting(x))
          return "value " + value + " out of range for Ipopt option '" + name + "'";
        options.numericOptions[name] = x;
        return "";
      }
      case Ipopt::OT_Integer: {
        size_t used = 0;
        const int k = std::stoi(value, &used);
        if (used != value.size()) throw std::invalid_argument(value);
        if (!option->IsValidIntegerSetting(k))
          return "value " + value + " out of range for Ipopt option '" + name + "'";
        options.intOptions[name] = k;
        return "";
      }
      case Ipopt::OT_String:
        if (!option->IsValidStringSetting(value))
          return "'" + value + "' is not a valid setting of Ipopt option '" + name + "'";
        options.stringOptions[name] = value;
        return "";
      default:
        return "Ipopt option '" + name + "' has an unknown type";
    }
  } catch (const std::exception&) {
    return "Ipopt option '" + name + "' expects " +
           (option->Type() == Ipopt::OT_Integer ? "an integer" : "a number") + ", got '" + value +
           "'";
  }
}

NlpSizes nlpSizes(const SparseNlp& nlp) {
  NlpSizes s;
  s.variables = nlp.numVariables();
  const int m = nlp.numConstraints();
  std::vector<double> xl(s.variables), xu(s.variables), gl(m), gu(m);
  nlp.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  for (int i = 0; i < m; ++i) (gl[i] == gu[i] ? s.equalityConstraints : s.inequalityConstraints)++;
  s.jacobianNonZeros = nlp.jacobianNonZeros();
  return s;
}

namespace {

// Whether anything Ipopt prints or decides uses its CPU clock: then the real one runs (see
// ipopt_clock.hpp).
bool reportsIpoptCpuTimes(const SolverOptions& options) {
  if (options.verbose) return true;
  const auto printLevel = options.intOptions.find("print_level");
  if (printLevel != options.intOptions.end() && printLevel->second > 0) return true;
  const auto timing = options.stringOptions.find("print_timing_statistics");
  if (timing != options.stringOptions.end() && timing->second == "yes") return true;
  return options.stringOptions.count("output_file") > 0 ||
         options.numericOptions.count("max_cpu_time") > 0;
}

// One Ipopt run; `linearSolver` empty: the caller's options decide.
void runIpopt(SparseNlp& nlp, const SolverOptions& options, const char* linearSolver,
              SolveReport& report) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto ipoptOptions = app->Options();
  // quiet unless asked: no banner, no iteration table
  ipoptOptions->SetStringValue("sb", "yes");
  ipoptOptions->SetIntegerValue("print_level", options.verbose ? 5 : 0);
  bool exactHessian = nlp.hasHessian();
  auto hess = options.stringOptions.find("hessian_approximation");
  if (hess != options.stringOptions.end()) exactHessian = exactHessian && hess->second == "exact";
  if (!exactHessian) ipoptOptions->SetStringValue("hessian_approximation", "limited-memory");
  if (linearSolver) {
    ipoptOptions->SetStringValue("linear_solver", linearSolver);
    // MA27's interface is colloco's own solver here: no HSL scaling routine (MC19) exists
    if (std::string(linearSolver) == "ma27")
      ipoptOptions->SetStringValue("linear_system_scaling", "none");
  }
  bool optionsOk = true;
  for (const auto& [name, value] : options.stringOptions)
    optionsOk = ipoptOptions->SetStringValue(name, value) && optionsOk;
  for (const auto& [name, value] : options.intOptions)
    optionsOk = ipoptOptions->SetIntegerValue(name, value) && optionsOk;
  for (const auto& [name, value] : options.numericOptions)
    optionsOk = ipoptOptions->SetNumericValue(name, value) && optionsOk;
  if (!exactHessian) ipoptOptions->SetStringValue("hessian_approximation", "limited-memory");
  if (nlp.hasInitialMultipliers() && !options.stringOptions.count("warm_start_init_point")) {
    ipoptOptions->SetStringValue("warm_start_init_point", "yes");
    for (const char* push :
         {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
          "warm_start_slack_bound_frac", "warm_start_mult_bound_push"})
      if (!options.numericOptions.count(push)) ipoptOptions->SetNumericValue(push, 1e-6);
    if (!options.numericOptions.count("mu_init")) ipoptOptions->SetNumericValue("mu_init", 1e-6);
  }

  // an empty file name: never read a stray ipopt.opt from the working directory
  Ipopt::ApplicationReturnStatus status = app->Initialize("");
  bool wallTimeExceeded = false;
  if (!optionsOk) status = Ipopt::Invalid_Option;
  if (status == Ipopt::Solve_Succeeded) {
    Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(nlp, options, exactHessian, report);
    {
      std::optional<detail::IpoptCheapClockScope> cheapClock;
      if (!reportsIpoptCpuTimes(options)) cheapClock.emplace();
      status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
    }
    wallTimeExceeded = tnlp->wallTimeExceeded();
    auto stats = app->Statistics();
    if (IsValid(stats)) report.iterations = stats->IterationCount();
    if (!tnlp->finalized()) {
      // Ipopt stopped before finalize_solution (e.g. invalid option): report the start point
      report.x.resize(nlp.numVariables());
      nlp.initialPoint(report.x.data());
      report.constraintViolation = std::numeric_limits<double>::quiet_NaN();
    }
  }
  report.ipoptReturnCode = static_cast<int>(status);
  report.status = statusName(status);
  if (wallTimeExceeded) report.status = "max_wall_time";
  report.converged =
      status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
}

}  // namespace

SolveReport solveWithIpopt(SparseNlp& nlp, const SolverOptions& options) {
  const auto start = Clock::now();
  const double cpuStart = threadCpuSeconds();
  SolveReport report;
  report.sizes = nlpSizes(nlp);
  const auto chosen = options.stringOptions.find("linear_solver");
  if (chosen != options.stringOptions.end() && chosen->second != "ma27") {
    report.linearSolver = chosen->second;
    runIpopt(nlp, options, nullptr, report);
  } else {
    // colloco's sparse LDLᵀ (see ipopt_linear_solver.hpp). Its order is static, so a badly
    // conditioned KKT system (degenerate active sets at a tiny barrier parameter) can defeat it
    // where MUMPS's threshold pivoting copes: when Ipopt fails in the step computation or the
    // restoration phase, the problem is solved again from the start with MUMPS.
    {
      detail::NativeLinearSolverScope nativeLinearSolver;
      report.linearSolver = "colloco";
      runIpopt(nlp, options, "ma27", report);
    }
    const bool explicitChoice = chosen != options.stringOptions.end();
    if (!explicitChoice &&
        (report.status == "restoration_failed" || report.status == "error_in_step")) {
      const std::string failed = report.status;
      const NlpSizes sizes = report.sizes;
      report = SolveReport{};
      report.sizes = sizes;
      report.linearSolver = "mumps";
      report.linearSolverNote = "colloco's factorization ended in " + failed + "; solved again";
      runIpopt(nlp, options, "mumps", report);
    }
  }
  report.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  report.cpuSeconds = threadCpuSeconds() - cpuStart;
  return report;
}

DerivativeCheck checkDerivatives(SparseNlp& nlp, const double* x0, double h) {
  const int n = nlp.numVariables(), m = nlp.numConstraints(), nnz = nlp.jacobianNonZeros();
  std::vector<double> x(x0, x0 + n), grad(n), g1(m), g2(m), vals(nnz);
  std::vector<int> rows(nnz), cols(nnz);
  nlp.jacobianStructure(rows.data(), cols.data());
  nlp.gradient(x.data(), true, grad.data());
  nlp.jacobianValues(x.data(), false, vals.data());
  // analytic Jacobian, dense, column-major (tests only)
  std::vector<double> jac(static_cast<size_t>(n) * m, 0.0);
  for (int k = 0; k < nnz; ++k) jac[static_cast<size_t>(cols[k]) * m + rows[k]] += vals[k];
  DerivativeCheck check;
  for (int j = 0; j < n; ++j) {
    const double step = h * (1.0 + std::abs(x0[j]));
    double f1 = 0, f2 = 0;
    x[j] = x0[j] + step;
    nlp.objective(x.data(), true, f1);
    nlp.constraints(x.data(), false, g1.data());
    x[j] = x0[j] - step;
    nlp.objective(x.data(), true, f2);
    nlp.constraints(x.data(), false, g2.data());
    x[j] = x0[j];
    const double df = (f1 - f2) / (2 * step);
    check.maxGradientError =
        std::max(check.maxGradientError, std::abs(df - grad[j]) / (1.0 + std::abs(df)));
    for (int i = 0; i < m; ++i) {
      const double dg = (g1[i] - g2[i]) / (2 * step);
      const double e = std::abs(dg - jac[static_cast<size_t>(j) * m + i]) / (1.0 + std::abs(dg));
      if (e > check.maxJacobianError) {
        check.maxJacobianError = e;
        check.worstRow = i;
        check.worstCol = j;
      }
    }
  }
  return check;
}

}  // namespace colloco
