#include "optimise/lbfgs_eigen.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.h>
#include <vector>

#include "optimise/lbfgs_nlopt.h"
#include "optimise/wolfe_line_search.h"

namespace tclvm::optimise::detail {
namespace {

// The newest options.memory (s, y) pairs, oldest first, in storage allocated once.
class PairMemory {
 public:
  explicit PairMemory(int capacity) : s_(capacity), y_(capacity), rho_(capacity), a_(capacity) {}
  bool empty() const { return count_ == 0; }
  void clear() { count_ = 0; }
  // Stores s = x_new - x, y = g_new - g if s'y > 0; false where it was not.
  bool push(const Eigen::VectorXd& x_new, const Eigen::VectorXd& x, const Eigen::VectorXd& g_new,
            const Eigen::VectorXd& g) {
    const int slot = (first_ + count_) % capacity();
    s_[slot] = x_new - x;
    y_[slot] = g_new - g;
    const double sy = s_[slot].dot(y_[slot]);
    if (!(sy > 0)) return false;
    rho_[slot] = 1 / sy;
    gamma_ = sy / y_[slot].squaredNorm();
    if (count_ < capacity()) ++count_;
    else first_ = (first_ + 1) % capacity();
    return true;
  }
  // d = -H g by the two-loop recursion (N&W alg. 7.4), H0 = gamma I.
  void direction(const Eigen::VectorXd& g, Eigen::VectorXd& d) {
    d = -g;
    for (int k = count_ - 1; k >= 0; --k) {
      const int i = (first_ + k) % capacity();
      a_[i] = rho_[i] * s_[i].dot(d);
      d.noalias() -= a_[i] * y_[i];
    }
    d *= gamma_;
    for (int k = 0; k < count_; ++k) {
      const int i = (first_ + k) % capacity();
      const double b = rho_[i] * y_[i].dot(d);
      d.noalias() += (a_[i] - b) * s_[i];
    }
  }

 private:
  int capacity() const { return static_cast<int>(s_.size()); }
  std::vector<Eigen::VectorXd> s_, y_;
  std::vector<double> rho_, a_;
  int first_ = 0, count_ = 0;
  double gamma_ = 1;
};

// An outcome NLopt also has, in its words (Summary::nlopt_result stays 0: NLopt did not run).
SegmentEnd ended(nlopt_result code) {
  SegmentEnd end = segment_end_of(code);
  end.nlopt_code = 0;
  return end;
}

SegmentEnd line_search_failed() {
  SegmentEnd end;
  end.line_search_gave_up = true;
  end.kind = Termination::Stalled;
  end.name = "LINE_SEARCH_FAILED";
  end.message = "stopped: the line search found no point meeting the strong Wolfe conditions (round-off limits "
                "further progress, or the gradient does not match the objective); the point is the best found";
  return end;
}

bool x_within_tolerance(const Eigen::VectorXd& x_old, const Eigen::VectorXd& x_new, double xtol_rel) {
  if (!(xtol_rel > 0)) return false;
  for (Eigen::Index i = 0; i < x_new.size(); ++i)
    if (!within_tolerance(x_old[i], x_new[i], xtol_rel, 0)) return false;
  return true;
}

}  // namespace

SegmentRunner eigen_segments(const LbfgsOptions& options) {
  return [&options](Evaluator& evaluate, const Eigen::VectorXd& x0, long budget) {
    const Eigen::Index n = x0.size();
    Eigen::VectorXd x = x0, g(n), d(n), xt(n), gt(n);
    double f = evaluate(x, g);
    long used = 1;
    if (evaluate.stopped()) return ended(NLOPT_FORCED_STOP);
    PairMemory memory(options.memory);
    const auto stopped = [&] { return evaluate.stopped(); };
    for (;;) {
      if (g.squaredNorm() == 0) return ended(NLOPT_SUCCESS);
      if (used >= budget) return ended(NLOPT_MAXEVAL_REACHED);
      memory.direction(g, d);
      double dphi0 = g.dot(d);
      if (!(dphi0 < 0)) {  // round-off made H indefinite along g: steepest descent afresh
        memory.clear();
        d = -g;
        dphi0 = -g.squaredNorm();
      }
      const double alpha0 = memory.empty() ? std::min(1.0, 1.0 / d.norm()) : 1.0;
      // A step below this changes no coordinate of x beyond its last bit.
      const double min_width = std::numeric_limits<double>::epsilon() * x.lpNorm<Eigen::Infinity>() /
                               d.lpNorm<Eigen::Infinity>();
      const LinePhi phi = [&](double alpha, double& dphi) {
        xt = x + alpha * d;
        const double v = evaluate(xt, gt);
        dphi = gt.dot(d);
        return v;
      };
      const LineSearch ls = strong_wolfe_search(phi, f, dphi0, alpha0, min_width, budget - used, stopped);
      used += ls.evaluations;
      switch (ls.outcome) {
        case LineSearch::Outcome::Stopped: return ended(NLOPT_FORCED_STOP);
        case LineSearch::Outcome::Budget: return ended(NLOPT_MAXEVAL_REACHED);
        case LineSearch::Outcome::Failed: return line_search_failed();
        case LineSearch::Outcome::Accepted: break;
      }
      if (evaluate.callbacks().step)
        evaluate.callbacks().step({evaluate.iteration(), ls.alpha, f, dphi0, ls.phi, ls.dphi});
      memory.push(xt, x, gt, g);
      const bool f_converged = within_tolerance(f, ls.phi, options.ftol_rel, options.ftol_abs);
      const bool x_converged = x_within_tolerance(x, xt, options.xtol_rel);
      x.swap(xt);
      g.swap(gt);
      f = ls.phi;
      if (f_converged) return ended(NLOPT_FTOL_REACHED);
      if (x_converged) return ended(NLOPT_XTOL_REACHED);
    }
  };
}

}  // namespace tclvm::optimise::detail
