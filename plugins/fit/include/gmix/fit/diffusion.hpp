#pragma once
// The one-dimensional diffusion model of the axial mixing:
// dc/dt = D d2c/dz2 on [0, L], zero flux at both ends, c(z, 0) = 1 below z_s = f L. Exact
// cosine-series solution, its Lacey index on S axial bins, and the fit of D to a measured curve.
#include <gmix/fit/fit.hpp>

#include <vector>

namespace gmix::fit {

struct DiffusionModel {
    Real L = 0.15;            // m, length of the bed
    Real f = 0.5;             // red fraction: z_s = f L
    int bins = 10;            // S
    bool s_minus_1 = true;    // Lacey denominator S-1 (the paper) or S
    bool bin_average = false; // f_i averaged over the bin instead of sampled at its centre
};

/// c(z, t) by the cosine series, truncated when the next term's bound falls below tol;
/// t <= 0 gives the initial step. terms (optional) receives the number of terms used.
GMIX_API Real diffusion_concentration(Real z, Real t, Real D, Real L, Real zs, Real tol = 1e-12,
                                      int* terms = nullptr);
/// Mean of c over [za, zb] (the bin-average variant).
GMIX_API Real diffusion_bin_average(Real za, Real zb, Real t, Real D, Real L, Real zs,
                                    Real tol = 1e-12);
/// Model Lacey index M(t) = 1 - sigma^2 / sigma0^2 with sigma_r = 0 (the same denominator as the
/// measured index).
GMIX_API Real diffusion_lacey(const DiffusionModel& m, Real t, Real D);
/// Late-time one-term form for z_s = L/2.
GMIX_API Real diffusion_lacey_late(const DiffusionModel& m, Real t, Real D);

struct DiffusionFit {
    Status status = Status::failed;
    Real D = NAN, sigma_D = NAN; // m^2/s, one-sigma from the covariance (Ceres) x s^2
    Real s2 = NAN, rms = NAN, r2 = NAN;
    std::size_t n = 0;
    std::string message;
};
/// Fit D to (t, M): scan log10 D on [lo, hi] (60 points), refine by Brent, then Ceres (on log10 D)
/// for the covariance; s^2 = SSR / (N - 1).
GMIX_API DiffusionFit fit_diffusion(const DiffusionModel& m, const std::vector<Real>& t,
                                    const std::vector<Real>& M, Real log10_lo = -8,
                                    Real log10_hi = -2);
/// RMS of M - M_model(D) over the finite points.
GMIX_API Real diffusion_rms(const DiffusionModel& m, const std::vector<Real>& t,
                            const std::vector<Real>& M, Real D);

/// The mixing time the model predicts for D, to compare with a measured curve's fit: the model
/// curve M(t; D) is sampled at 1000 points from t = 0 to the time it reaches threshold (t99),
/// and fitted with M = 1 - exp(-(t - t0) / tm) like a measured index. All three scale as L^2/D.
struct DiffusionPrediction {
    Status status = Status::failed;
    Real tm = NAN, t0 = NAN, t99 = NAN; // s
};
GMIX_API DiffusionPrediction predict_mixing(const DiffusionModel& m, Real D, Real threshold = 0.99);

/// Mean-squared displacement of bounded 1-D diffusion with a uniform start (reflecting ends):
/// L^2/6 - 16 L^2/pi^4 sum_{n odd} n^-4 exp(-n^2 pi^2 D dt / L^2).
GMIX_API Real confined_msd(Real dt, Real D, Real L);

} // namespace gmix::fit
