#pragma once
// gmix::fit: least-squares fits for the analysis observers (libgmixfit.so, on Ceres). Ceres and
// glog stay inside the library: this header includes neither.
#include <gmix/core/types.hpp>

#include <functional>
#include <string>
#include <vector>

namespace gmix::fit {

enum class Status {
    converged,      // a valid fit
    not_rising,     // the data do not rise towards 1: no mixing time
    plateau_only,   // every point is already at the threshold: no transient to fit
    too_few_points, // fewer finite points than parameters + 1
    failed          // the solver did not converge
};
GMIX_API const char* status_name(Status s);

/// M(t) = 1 - exp(-(t - t0) / tm), fitted by Levenberg-Marquardt (analytic Jacobian) with tm > 0.
struct MixingFit {
    Status status = Status::failed;
    Real tm = NAN, t0 = NAN;             // s
    Real sigma_tm = NAN, sigma_t0 = NAN; // one-sigma errors: C = s^2 (J^T J)^-1
    Real rho = NAN;                      // correlation of tm and t0
    Real s2 = NAN;                       // residual variance SSR / (N - 2)
    Real r2 = NAN;                       // coefficient of determination
    Real t99 = NAN;                      // t0 + tm ln(1 / (1 - threshold)) from the fit
    std::size_t n = 0;                   // points used (finite and inside the window)
    std::size_t dropped = 0;             // non-finite points left out
    Real t_start = NAN, t_end = NAN;     // window used
    int iterations = 0;
    std::string message; // why, for anything but converged
};

struct MixingFitOptions {
    Real threshold = 0.99;    // for t99 and the plateau test
    Real fit_start_m = -kInf; // first point used: first t with M >= this (default: all)
    Real fit_end_factor = 0;  // > 0: use t <= factor x (first t with M >= threshold)
};

GMIX_API MixingFit fit_mixing(const std::vector<Real>& t, const std::vector<Real>& m,
                              const MixingFitOptions& opt = {});

/// The same model minimised by Nelder-Mead (the paper's method), for cross-checks.
GMIX_API MixingFit fit_mixing_nelder_mead(const std::vector<Real>& t, const std::vector<Real>& m,
                                          Real tm0, Real t0_0);

/// First time the series reaches y >= threshold, linearly interpolated; NaN if never.
GMIX_API Real first_crossing(const std::vector<Real>& t, const std::vector<Real>& y,
                             Real threshold);

/// y = a x^alpha by least squares of log y on log x: alpha and log a with standard errors.
struct PowerLawFit {
    Status status = Status::failed;
    Real alpha = NAN, sigma_alpha = NAN, log_a = NAN, sigma_log_a = NAN, r2 = NAN;
    std::size_t n = 0;
};
GMIX_API PowerLawFit fit_power_law(const std::vector<Real>& x, const std::vector<Real>& y);

/// One parameter p of y = f(x, p) (with df/dp), least squares on Ceres, p >= lower.
struct OneParameterFit {
    Status status = Status::failed;
    Real p = NAN, sigma_p = NAN, s2 = NAN, r2 = NAN;
    std::size_t n = 0;
    int iterations = 0;
};
GMIX_API OneParameterFit fit_one_parameter(const std::function<Real(Real x, Real p)>& f,
                                           const std::function<Real(Real x, Real p)>& dfdp,
                                           const std::vector<Real>& x, const std::vector<Real>& y,
                                           Real p0, Real lower = -kInf);

} // namespace gmix::fit
