// The 1-D diffusion model of the axial Lacey curve (docs/methods.md).
#include <gmix/fit/diffusion.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gmix::fit {
namespace {
constexpr Real pi = std::numbers::pi;
constexpr int max_terms = 2'000'000;

/// Brent's minimisation of f on [a, b] (no derivatives), to relative tolerance tol in x.
template <class F>
Real brent_min(F&& f, Real a, Real b, Real tol = 1e-10) {
    const Real c = 0.5 * (3 - std::sqrt(5.0));
    Real x = a + c * (b - a), w = x, v = x, fx = f(x), fw = fx, fv = fx, d = 0, e = 0;
    for (int it = 0; it < 200; ++it) {
        const Real m = 0.5 * (a + b), tol1 = tol * std::abs(x) + 1e-14, tol2 = 2 * tol1;
        if (std::abs(x - m) <= tol2 - 0.5 * (b - a)) break;
        bool golden = true;
        if (std::abs(e) > tol1) {
            Real r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), p = (x - v) * q - (x - w) * r;
            q = 2 * (q - r);
            if (q > 0) p = -p;
            q = std::abs(q);
            const Real etemp = e;
            e = d;
            if (std::abs(p) < std::abs(0.5 * q * etemp) && p > q * (a - x) && p < q * (b - x)) {
                d = p / q;
                const Real u = x + d;
                if (u - a < tol2 || b - u < tol2) d = x < m ? tol1 : -tol1;
                golden = false;
            }
        }
        if (golden) {
            e = (x >= m ? a : b) - x;
            d = c * e;
        }
        const Real u = std::abs(d) >= tol1 ? x + d : x + (d > 0 ? tol1 : -tol1);
        const Real fu = f(u);
        if (fu <= fx) {
            (u >= x ? a : b) = x;
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            (u < x ? a : b) = u;
            if (fu <= fw || w == x) {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u;
                fv = fu;
            }
        }
    }
    return x;
}
} // namespace

Real diffusion_concentration(Real z, Real t, Real D, Real L, Real zs, Real tol, int* terms) {
    if (terms) *terms = 0;
    if (!std::isfinite(t) || !std::isfinite(D)) return NAN;
    if (t <= 0 || D <= 0) return z < zs ? 1.0 : 0.0;
    const Real a = pi * pi * D * t / (L * L);
    Real c = zs / L;
    int n = 1;
    for (; n <= max_terms; ++n) {
        const Real amp = 2 / (n * pi) * std::exp(-n * n * a);
        if (amp < tol) break;
        c += amp * std::sin(n * pi * zs / L) * std::cos(n * pi * z / L);
    }
    if (terms) *terms = n - 1;
    return c;
}

Real diffusion_bin_average(Real za, Real zb, Real t, Real D, Real L, Real zs, Real tol) {
    const Real dz = zb - za;
    if (!std::isfinite(t) || !std::isfinite(D)) return NAN;
    if (t <= 0 || D <= 0) return std::clamp((std::min(zb, zs) - za) / dz, 0.0, 1.0);
    const Real a = pi * pi * D * t / (L * L);
    Real c = zs / L;
    for (int n = 1; n <= max_terms; ++n) {
        const Real amp = 2 / (n * pi) * std::exp(-n * n * a);
        if (amp < tol) break;
        const Real avg =
            L / (n * pi * dz) * (std::sin(n * pi * zb / L) - std::sin(n * pi * za / L));
        c += amp * std::sin(n * pi * zs / L) * avg;
    }
    return c;
}

Real diffusion_lacey(const DiffusionModel& m, Real t, Real D) {
    const int S = m.bins;
    const Real zs = m.f * m.L, dz = m.L / S;
    Real ss = 0;
    for (int i = 0; i < S; ++i) {
        const Real fi = m.bin_average ? diffusion_bin_average(i * dz, (i + 1) * dz, t, D, m.L, zs)
                                      : diffusion_concentration((i + 0.5) * dz, t, D, m.L, zs);
        ss += (fi - m.f) * (fi - m.f);
    }
    const Real sigma2 = ss / (m.s_minus_1 ? S - 1 : S);
    return 1 - sigma2 / (m.f * (1 - m.f));
}

Real diffusion_lacey_late(const DiffusionModel& m, Real t, Real D) {
    const Real S = m.bins;
    const Real pre = m.s_minus_1 ? 8 * S / (pi * pi * (S - 1)) : 8 / (pi * pi);
    return 1 - pre * std::exp(-2 * pi * pi * D * t / (m.L * m.L));
}

DiffusionPrediction predict_mixing(const DiffusionModel& m, Real D, Real threshold) {
    DiffusionPrediction p;
    if (!(D > 0) || !std::isfinite(D) || !(threshold > 0 && threshold < 1)) return p;
    // t99 by doubling then bisection (M rises monotonically from 0 towards 1)
    Real lo = 0, hi = 0.01 * m.L * m.L / D;
    for (int k = 0; k < 200 && diffusion_lacey(m, hi, D) < threshold; ++k) {
        lo = hi;
        hi *= 2;
    }
    if (diffusion_lacey(m, hi, D) < threshold) return p;
    for (int k = 0; k < 100 && hi - lo > 1e-12 * hi; ++k) {
        const Real mid = 0.5 * (lo + hi);
        (diffusion_lacey(m, mid, D) < threshold ? lo : hi) = mid;
    }
    p.t99 = hi;
    constexpr int N = 1000;
    std::vector<Real> t(N), M(N);
    for (int k = 0; k < N; ++k) {
        t[k] = p.t99 * static_cast<Real>(k) / (N - 1);
        M[k] = diffusion_lacey(m, t[k], D);
    }
    MixingFitOptions o;
    o.threshold = threshold;
    const MixingFit f = fit_mixing(t, M, o);
    p.status = f.status;
    p.tm = f.tm;
    p.t0 = f.t0;
    return p;
}

Real diffusion_rms(const DiffusionModel& m, const std::vector<Real>& t, const std::vector<Real>& M,
                   Real D) {
    Real ss = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < std::min(t.size(), M.size()); ++k)
        if (std::isfinite(t[k]) && std::isfinite(M[k])) {
            const Real r = M[k] - diffusion_lacey(m, t[k], D);
            ss += r * r;
            ++n;
        }
    return n ? std::sqrt(ss / static_cast<Real>(n)) : NAN;
}

DiffusionFit fit_diffusion(const DiffusionModel& m, const std::vector<Real>& t,
                           const std::vector<Real>& M, Real lo, Real hi) {
    DiffusionFit out;
    std::vector<Real> ts, ms;
    for (std::size_t k = 0; k < std::min(t.size(), M.size()); ++k)
        if (std::isfinite(t[k]) && std::isfinite(M[k])) {
            ts.push_back(t[k]);
            ms.push_back(M[k]);
        }
    out.n = ts.size();
    if (out.n < 2) {
        out.status = Status::too_few_points;
        out.message = "fewer than 2 finite points";
        return out;
    }
    auto ssr = [&](Real lg) {
        const Real D = std::pow(10.0, lg);
        Real s = 0;
        for (std::size_t k = 0; k < ts.size(); ++k) {
            const Real r = ms[k] - diffusion_lacey(m, ts[k], D);
            s += r * r;
        }
        return s;
    };
    constexpr int scan = 60;
    std::vector<Real> xs(scan), fs(scan);
    int best = 0;
    for (int i = 0; i < scan; ++i) {
        xs[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / (scan - 1);
        fs[static_cast<std::size_t>(i)] = ssr(xs[static_cast<std::size_t>(i)]);
        if (fs[static_cast<std::size_t>(i)] < fs[static_cast<std::size_t>(best)]) best = i;
    }
    const Real a = xs[static_cast<std::size_t>(std::max(best - 1, 0))],
               b = xs[static_cast<std::size_t>(std::min(best + 1, scan - 1))];
    const Real lg = brent_min(ssr, a, b);
    if (best == 0 || best == scan - 1) {
        out.status = Status::failed;
        out.message = "the best D lies at the edge of the search range [1e" + std::to_string(lo) +
                      ", 1e" + std::to_string(hi) + "] m^2/s";
        out.D = std::pow(10.0, lg);
        return out;
    }
    // Ceres on p = log10 D, for the covariance; the model derivative by central differences.
    auto fn = [&](Real x, Real p) { return diffusion_lacey(m, x, std::pow(10.0, p)); };
    auto dfdp = [&](Real x, Real p) {
        const Real h = 1e-5;
        return (fn(x, p + h) - fn(x, p - h)) / (2 * h);
    };
    const OneParameterFit f = fit_one_parameter(fn, dfdp, ts, ms, lg);
    if (f.status != Status::converged) {
        out.status = f.status;
        out.message = "the Ceres refinement did not converge";
        return out;
    }
    out.D = std::pow(10.0, f.p);
    out.sigma_D = std::log(10.0) * out.D * f.sigma_p;
    out.s2 = f.s2;
    out.r2 = f.r2;
    out.rms = diffusion_rms(m, ts, ms, out.D);
    out.status = Status::converged;
    return out;
}

Real confined_msd(Real dt, Real D, Real L) {
    const Real a = pi * pi * D * dt / (L * L);
    Real s = 0;
    for (int n = 1; n < max_terms; n += 2) {
        const Real term = std::exp(-n * n * a) / (static_cast<Real>(n) * n * n * n);
        s += term;
        if (term < 1e-18) break;
    }
    return L * L / 6 - 16 * L * L / (pi * pi * pi * pi) * s;
}

} // namespace gmix::fit
