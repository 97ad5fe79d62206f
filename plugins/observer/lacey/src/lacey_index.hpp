#pragma once
// The Lacey mixing index with equal-mass bins, as pure functions of coordinates, masses and
// labels, so that it can be tested without a scene.
#include <gmix/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace gmix::lacey {

enum class Denominator { s_minus_1, s };

/// The random-mixture variance sigma_r^2. effective_count: f(1-f) times the mean over bins of
/// sum(m^2) / (sum m)^2, the variance of a bin's mass fraction when every particle is red with
/// probability f whatever its size (polydisperse beds); count: f(1-f) / n_mean, the monodisperse
/// form with n_mean particles per bin.
enum class RandomVariance { effective_count, count };

/// How sigma^2 and sigma_r^2 are formed.
struct Variance {
    Denominator den = Denominator::s_minus_1;
    RandomVariance random = RandomVariance::effective_count;
    Variance(Denominator d = Denominator::s_minus_1, // NOLINT: implicit on purpose
             RandomVariance r = RandomVariance::effective_count)
        : den(d), random(r) {}
};

struct Result {
    Real M = NAN;      // Lacey index
    Real sigma2 = NAN; // variance of the bin fractions
    Real sigma0 = NAN; // f (1 - f): segregated variance
    Real sigmar = NAN; // random-mixture variance (see RandomVariance)
    Real f = NAN;      // global red mass fraction
    Real n_mean = NAN; // mean particles per (non-empty) bin
    Real n_eff = NAN;  // effective particles per bin: 1 / mean over bins of sum(m^2)/(sum m)^2
    int s_eff = 0;     // non-empty bins
};

/// Equal-mass bins along one coordinate over the subset idx (sorted by coordinate, ties by
/// index): bin = min(S - 1, floor(S (C_i + m_i / 2) / M)), C_i the exclusive cumulative mass.
inline void equal_mass_bins(const std::vector<Real>& coord, const std::vector<Real>& mass,
                            std::vector<std::size_t> idx, int S, std::vector<int>& bin,
                            int offset = 0) {
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
        return coord[a] < coord[b] || (coord[a] == coord[b] && a < b);
    });
    Real total = 0;
    for (std::size_t i : idx) total += mass[i];
    Real c = 0;
    for (std::size_t i : idx) {
        int b = total > 0 ? static_cast<int>(std::floor(S * (c + 0.5 * mass[i]) / total)) : 0;
        b = std::clamp(b, 0, S - 1);
        bin[i] = offset + b;
        c += mass[i];
    }
}

/// Bins by fixed upper edges (frozen bins): the first edge >= coordinate; edges ascending.
inline int bin_by_edges(Real x, const std::vector<Real>& upper) {
    const auto it = std::lower_bound(upper.begin(), upper.end(), x);
    return static_cast<int>(std::min<std::ptrdiff_t>(
        it - upper.begin(), static_cast<std::ptrdiff_t>(upper.size()) - 1));
}

/// The index from a bin assignment (bins 0..S-1; empty bins are dropped from S_eff).
inline Result index(const std::vector<int>& bin, const std::vector<Real>& mass,
                    const std::vector<int>& red, int S, Variance var) {
    Result r;
    const Denominator den = var.den;
    std::vector<Real> mb(static_cast<std::size_t>(S), 0), ma(static_cast<std::size_t>(S), 0),
        m2(static_cast<std::size_t>(S), 0);
    std::vector<int> nb(static_cast<std::size_t>(S), 0);
    Real mt = 0, mr = 0;
    for (std::size_t i = 0; i < bin.size(); ++i) {
        const std::size_t b = static_cast<std::size_t>(bin[i]);
        mb[b] += mass[i];
        m2[b] += mass[i] * mass[i];
        nb[b] += 1;
        if (red[i]) {
            ma[b] += mass[i];
            mr += mass[i];
        }
        mt += mass[i];
    }
    for (int b = 0; b < S; ++b) r.s_eff += nb[static_cast<std::size_t>(b)] > 0;
    if (r.s_eff < 2 || mt <= 0) return r;
    r.f = mr / mt;
    Real ss = 0, inv_eff = 0;
    for (int b = 0; b < S; ++b)
        if (nb[static_cast<std::size_t>(b)] > 0) {
            const std::size_t u = static_cast<std::size_t>(b);
            const Real fb = ma[u] / mb[u];
            ss += (fb - r.f) * (fb - r.f);
            inv_eff += m2[u] / (mb[u] * mb[u]);
        }
    inv_eff /= r.s_eff;
    r.n_eff = 1 / inv_eff;
    r.sigma2 = ss / (den == Denominator::s_minus_1 ? r.s_eff - 1 : r.s_eff);
    r.n_mean = static_cast<Real>(bin.size()) / r.s_eff;
    r.sigma0 = r.f * (1 - r.f);
    r.sigmar = var.random == RandomVariance::count ? r.sigma0 / r.n_mean : r.sigma0 * inv_eff;
    const Real d = r.sigmar - r.sigma0;
    r.M = d != 0 ? (r.sigma2 - r.sigma0) / d : NAN;
    return r;
}

/// Axial: S equal-mass bins along one coordinate.
inline Result axial(const std::vector<Real>& z, const std::vector<Real>& mass,
                    const std::vector<int>& red, int S, Variance den) {
    std::vector<int> bin(z.size(), 0);
    std::vector<std::size_t> idx(z.size());
    std::iota(idx.begin(), idx.end(), 0);
    equal_mass_bins(z, mass, idx, S, bin);
    return index(bin, mass, red, S, den);
}

/// Cross-section: Sx equal-mass slabs along x, each cut into Sy equal-mass cells along y.
inline Result cross_section(const std::vector<Real>& x, const std::vector<Real>& y,
                            const std::vector<Real>& mass, const std::vector<int>& red, int Sx,
                            int Sy, Variance den, std::vector<int>* cells = nullptr) {
    std::vector<int> slab(x.size(), 0), bin(x.size(), 0);
    std::vector<std::size_t> idx(x.size());
    std::iota(idx.begin(), idx.end(), 0);
    equal_mass_bins(x, mass, idx, Sx, slab);
    for (int s = 0; s < Sx; ++s) {
        std::vector<std::size_t> in;
        for (std::size_t i = 0; i < x.size(); ++i)
            if (slab[i] == s) in.push_back(i);
        equal_mass_bins(y, mass, in, Sy, bin, s * Sy);
    }
    if (cells) *cells = bin;
    return index(bin, mass, red, Sx * Sy, den);
}

} // namespace gmix::lacey
