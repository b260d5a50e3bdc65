#include "optimise/wolfe_line_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "util/error.h"

namespace tclvm::optimise {
namespace {

constexpr long kMaxZoomTrials = 100;  // each cuts the bracket by 10% at least: a backstop only

// The minimiser of the cubic through (a, fa, da) and (b, fb, db) (N&W eq. 3.59), or NaN
// where it has none.
double cubic_minimiser(double a, double fa, double da, double b, double fb, double db) {
  const double d1 = da + db - 3 * (fa - fb) / (a - b);
  const double disc = d1 * d1 - da * db;
  if (!(disc >= 0)) return std::numeric_limits<double>::quiet_NaN();
  const double d2 = std::copysign(std::sqrt(disc), b - a);
  const double denom = db - da + 2 * d2;
  if (denom == 0) return std::numeric_limits<double>::quiet_NaN();
  return b - (b - a) * (db + d2 - d1) / denom;
}

struct Point {
  double alpha, phi, dphi;
};

}  // namespace

LineSearch strong_wolfe_search(const LinePhi& phi, double phi0, double dphi0, double alpha0, double min_width,
                               long max_evaluations, const std::function<bool()>& stopped) {
  if (!(dphi0 < 0))
    throw Error("strong_wolfe_search: phi'(0) = " + std::to_string(dphi0) + " is not a descent direction");
  if (!(alpha0 > 0) || !std::isfinite(alpha0))
    throw Error("strong_wolfe_search: first step " + std::to_string(alpha0) + " must be finite and > 0");
  LineSearch r;
  // false: stop here (r.outcome says why)
  const auto evaluate = [&](double a) {
    if (r.evaluations >= max_evaluations) {
      r.outcome = LineSearch::Outcome::Budget;
      return false;
    }
    r.alpha = a;
    r.dphi = 0;
    r.phi = phi(a, r.dphi);
    ++r.evaluations;
    if (stopped && stopped()) {
      r.outcome = LineSearch::Outcome::Stopped;
      return false;
    }
    return true;
  };
  const auto too_far = [&](double a, double v) { return !std::isfinite(v) || v > phi0 + kWolfeC1 * a * dphi0; };
  const auto flat_enough = [&](double dv) { return std::abs(dv) <= -kWolfeC2 * dphi0; };
  const Point start{0, phi0, dphi0};

  // Bracketing (alg. 3.5): longer steps while the objective still falls steeply.
  Point prev = start, lo, hi;
  double a = alpha0;
  for (bool first = true;; first = false) {
    if (!evaluate(a)) return r;
    const Point p{a, r.phi, r.dphi};
    if (too_far(a, p.phi) || (!first && p.phi >= prev.phi)) {
      lo = prev;
      hi = p;
      break;
    }
    if (flat_enough(p.dphi)) {
      r.outcome = LineSearch::Outcome::Accepted;
      return r;
    }
    if (p.dphi >= 0) {
      lo = p;
      hi = prev;
      break;
    }
    // Still falling: the cubic's minimiser beyond a, within [1.1, 4] times the last stride.
    const double stride = a - prev.alpha;
    const double next = cubic_minimiser(prev.alpha, prev.phi, prev.dphi, a, p.phi, p.dphi);
    a = std::isfinite(next) && next > a ? std::clamp(next, a + 1.1 * stride, a + 4 * stride) : a + 4 * stride;
    prev = p;
  }

  // Zoom (alg. 3.6): lo always has sufficient decrease and the lowest value so far; the
  // bracket [lo, hi] (either order) holds a strong Wolfe point.
  for (long trial = 0; trial < kMaxZoomTrials; ++trial) {
    const double width = hi.alpha - lo.alpha;
    const double round_off = std::numeric_limits<double>::epsilon() * std::max(std::abs(lo.alpha), std::abs(hi.alpha));
    if (std::abs(width) <= std::max(min_width, round_off)) break;
    double t;
    if (std::isfinite(hi.phi)) {
      t = cubic_minimiser(lo.alpha, lo.phi, lo.dphi, hi.alpha, hi.phi, hi.dphi);
      const double inner_lo = std::min(lo.alpha, hi.alpha) + 0.1 * std::abs(width);
      const double inner_hi = std::max(lo.alpha, hi.alpha) - 0.1 * std::abs(width);
      t = std::isfinite(t) ? std::clamp(t, inner_lo, inner_hi) : lo.alpha + 0.5 * width;
    } else {
      t = lo.alpha + 0.1 * width;  // no value at the far end to interpolate: back off hard
    }
    if (!evaluate(t)) return r;
    const Point p{t, r.phi, r.dphi};
    if (too_far(t, p.phi) || p.phi >= lo.phi) {
      hi = p;
    } else {
      if (flat_enough(p.dphi)) {
        r.outcome = LineSearch::Outcome::Accepted;
        return r;
      }
      if (p.dphi * width >= 0) hi = lo;
      lo = p;
    }
  }
  r.outcome = LineSearch::Outcome::Failed;
  return r;
}

}  // namespace tclvm::optimise
