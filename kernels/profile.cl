// The stationary profiles: k(x, x') = variance * f(r2), r2 = sum_d w[d] (x_d - x'_d)^2, and
// the derivatives the gradients need, df/dr2 and df/dalpha (the rational quadratic's shape).
// With w = 1 / lengthscale^2 these are GPmat's rbf, matern32, matern52 and ratquad.
//
// This file is OpenCL C and C++ at once: kernels/stationary.cl calls it on the device and
// CpuBackend includes it (lib/compute/cpu/profile_formulas.h), so each formula is written once.
// A new profile is one more branch here and one value of compute::Profile::Kind.
#define TCLVM_PROFILE_SQEXP 0
#define TCLVM_PROFILE_MATERN32 1
#define TCLVM_PROFILE_MATERN52 2
#define TCLVM_PROFILE_RATQUAD 3

inline void tclvm_profile(const int kind, const double alpha, const double r2, double* f,
                          double* df_dr2, double* df_dalpha) {
  *df_dalpha = 0;
  if (kind == TCLVM_PROFILE_MATERN32) {
    // f = (1 + r) e^-r with r = sqrt(3 r2); df/dr = -r e^-r, dr/dr2 = 3 / (2 r): no 1/r at 0.
    const double r = sqrt(3.0 * r2), e = exp(-r);
    *f = (1.0 + r) * e;
    *df_dr2 = -1.5 * e;
  } else if (kind == TCLVM_PROFILE_MATERN52) {
    // f = (1 + r + r^2 / 3) e^-r with r = sqrt(5 r2); df/dr = -(r / 3)(1 + r) e^-r.
    const double r = sqrt(5.0 * r2), e = exp(-r);
    *f = (1.0 + r + r * r / 3.0) * e;
    *df_dr2 = -(5.0 / 6.0) * (1.0 + r) * e;
  } else if (kind == TCLVM_PROFILE_RATQUAD) {
    // f = u^-alpha with u = 1 + r2 / (2 alpha); the squared exponential as alpha -> inf.
    const double u = 1.0 + r2 / (2.0 * alpha), fu = pow(u, -alpha);
    *f = fu;
    *df_dr2 = -0.5 * fu / u;
    *df_dalpha = fu * ((u - 1.0) / u - log(u));
  } else {
    const double e = exp(-0.5 * r2);
    *f = e;
    *df_dr2 = -0.5 * e;
  }
}
