#pragma once
// The free surface of a granular bed and the angle of a straight fit to it: the geometry of the
// two angle-of-repose observers (heap_angle, drum_angle), free of any scene so that it can be
// tested on beds of known slope.
//
// A surface is read from points (s, top): s a horizontal coordinate, top = the height of a
// particle's highest point (centre + radius). Over bins of width w along s, the surface point of
// a bin is its highest top, at the s of the particle that has it.
#include <gmix/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

namespace gmix::repose {

struct SurfacePoint {
    Real s = 0, top = 0;
};

/// The highest top per bin of width w, ordered by s. Points with a non-finite s are skipped.
inline std::vector<SurfacePoint> surface(const std::vector<Real>& s, const std::vector<Real>& top,
                                         Real w) {
    std::vector<SurfacePoint> out;
    if (s.empty() || !(w > 0)) return out;
    Real lo = std::numeric_limits<Real>::infinity(), hi = -lo;
    for (Real x : s)
        if (std::isfinite(x)) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
    if (!(hi >= lo)) return out;
    const auto nb = static_cast<std::size_t>(std::floor((hi - lo) / w)) + 1;
    std::vector<SurfacePoint> best(nb, {0, -std::numeric_limits<Real>::infinity()});
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (!std::isfinite(s[i])) continue;
        const auto b = std::min(nb - 1, static_cast<std::size_t>((s[i] - lo) / w));
        if (top[i] > best[b].top) best[b] = {s[i], top[i]};
    }
    for (const auto& p : best)
        if (std::isfinite(p.top)) out.push_back(p);
    return out;
}

struct LineFit {
    Real a = NAN, b = NAN; // top = a + b s
    Real sigma_b = NAN;    // standard error of the slope from the residuals (n >= 3)
    std::size_t n = 0;
    Real angle_deg() const { return std::atan(b) * 180 / std::numbers::pi; }
    /// Standard error of the angle (degrees): d(atan b)/db = 1/(1 + b^2).
    Real sigma_angle_deg() const { return sigma_b / (1 + b * b) * 180 / std::numbers::pi; }
};

/// Least squares top = a + b s over the points with keep(point) true; needs 3 points.
template <class Keep>
LineFit fit_line(const std::vector<SurfacePoint>& pts, Keep keep) {
    LineFit f;
    Real ss = 0, st = 0;
    for (const auto& p : pts)
        if (keep(p)) {
            ss += p.s;
            st += p.top;
            ++f.n;
        }
    if (f.n < 3) return f;
    const Real n = static_cast<Real>(f.n), ms = ss / n, mt = st / n;
    Real sxx = 0, sxy = 0;
    for (const auto& p : pts)
        if (keep(p)) {
            sxx += (p.s - ms) * (p.s - ms);
            sxy += (p.s - ms) * (p.top - mt);
        }
    if (!(sxx > 0)) return f;
    f.b = sxy / sxx;
    f.a = mt - f.b * ms;
    Real rss = 0;
    for (const auto& p : pts)
        if (keep(p)) {
            const Real r = p.top - f.a - f.b * p.s;
            rss += r * r;
        }
    f.sigma_b = std::sqrt(rss / (n - 2) / sxx);
    return f;
}

/// A conical heap on a floor: per azimuth sector, the surface over the distance from the heap's
/// vertical axis, fitted between the heights fit_lo x H and fit_hi x H above the floor (H the
/// apex height: the rounded apex and the thin toe are left out); the angle of each sector is
/// atan(-slope).
struct HeapInput {
    std::vector<Real> rho, phi, top; // distance from the axis, azimuth (rad), top above floor (m)
    Real bin_width = 0;              // m
    int sectors = 8;
    Real fit_lo = 0.2, fit_hi = 0.8;
};
struct HeapResult {
    std::vector<Real> sector_deg;       // NaN where a sector had fewer than 3 surface points
    Real angle_deg = NAN, sd_deg = NAN; // mean and standard deviation over the fitted sectors
    Real height = NAN;                  // apex: the highest surface point above the floor (m)
    Real foot_radius = NAN;             // mean radius where the fitted lines meet the floor (m)
    int fitted = 0;
};

inline HeapResult heap(const HeapInput& in) {
    HeapResult r;
    r.sector_deg.assign(static_cast<std::size_t>(in.sectors), NAN);
    if (in.top.empty()) return r;
    r.height = *std::max_element(in.top.begin(), in.top.end());
    const Real lo = in.fit_lo * r.height, hi = in.fit_hi * r.height;
    const Real two_pi = 2 * std::numbers::pi;
    Real sum = 0, sum2 = 0, foot = 0;
    for (int k = 0; k < in.sectors; ++k) {
        std::vector<Real> s, t;
        for (std::size_t i = 0; i < in.top.size(); ++i) {
            Real a = std::fmod(in.phi[i], two_pi);
            if (a < 0) a += two_pi;
            const int sec = std::min(in.sectors - 1, static_cast<int>(a / two_pi * in.sectors));
            if (sec != k) continue;
            s.push_back(in.rho[i]);
            t.push_back(in.top[i]);
        }
        const auto pts = surface(s, t, in.bin_width);
        const LineFit f =
            fit_line(pts, [&](const SurfacePoint& p) { return p.top >= lo && p.top <= hi; });
        if (!std::isfinite(f.b) || !(f.b < 0)) continue;
        const Real deg = std::atan(-f.b) * 180 / std::numbers::pi;
        r.sector_deg[static_cast<std::size_t>(k)] = deg;
        sum += deg;
        sum2 += deg * deg;
        foot += -f.a / f.b;
        ++r.fitted;
    }
    if (r.fitted > 0) {
        const Real n = r.fitted;
        r.angle_deg = sum / n;
        r.sd_deg =
            n > 1 ? std::sqrt(std::max<Real>(0, (sum2 - n * r.angle_deg * r.angle_deg) / (n - 1)))
                  : NAN;
        r.foot_radius = foot / n;
    }
    return r;
}

/// The free surface of a bed in a drum's cross-section (s horizontal, top vertical), fitted over
/// the middle of the chord: the points with s in [s_lo + fit_lo c, s_lo + fit_hi c], c = s_hi -
/// s_lo the width of the surface. The angle is |atan(slope)|.
struct DrumResult {
    Real angle_deg = NAN, sigma_deg = NAN; // the angle and the standard error of this fit
    Real chord = NAN;                      // m
    std::size_t points = 0;                // surface points fitted
};

inline DrumResult drum(const std::vector<Real>& s, const std::vector<Real>& top, Real bin_width,
                       Real fit_lo, Real fit_hi) {
    DrumResult r;
    const auto pts = surface(s, top, bin_width);
    if (pts.size() < 3) return r;
    const Real s0 = pts.front().s, c = pts.back().s - s0;
    const Real a = s0 + fit_lo * c, b = s0 + fit_hi * c;
    const LineFit f = fit_line(pts, [&](const SurfacePoint& p) { return p.s >= a && p.s <= b; });
    r.chord = c;
    r.points = f.n;
    if (!std::isfinite(f.b)) return r;
    r.angle_deg = std::fabs(f.angle_deg());
    r.sigma_deg = f.sigma_angle_deg();
    return r;
}

} // namespace gmix::repose
