#pragma once
// Circulation and transport analysis as plain functions
// and small state machines over samples, so that the tests can feed synthetic trajectories and
// the observers in transport.cpp only gather samples from the scene.
#include <gmix/core/types.hpp>
#include <gmix/fit/diffusion.hpp>
#include <gmix/fit/fit.hpp>
#include <gmix/io/state.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

namespace gmix::transport {

/// Quadrant of (x, y) around the axis: floor(mod(atan2(y, x), 2 pi) / (pi / 2)), half-open and
/// counter-clockwise, decided by signs only (no rounding at the boundaries).
inline int quadrant(Real x, Real y) {
    if (x > 0 && y >= 0) return 0;
    if (x <= 0 && y > 0) return 1;
    if (x < 0 && y <= 0) return 2;
    if (x >= 0 && y < 0) return 3;
    return 0; // the origin
}

struct Cycle {
    std::int64_t id = 0;
    Real t_start = 0, t_end = 0; // s (absolute time)
    Real dz = 0;                 // axial displacement over the cycle (m)
};

/// Per-particle state of the quadrant counter (section 3).
struct CycleState {
    bool has = false, started = false;
    int q = 0;
    std::int64_t count = 0, next = 0; // C and the value that completes the current cycle
    Real t = 0, x = 0, y = 0, z = 0;  // last accepted sample
    Real t_mark = 0, z_mark = 0;      // last cycle mark
};

struct CycleDetector {
    int sign = 1;              // +1: counter-clockwise (Omega_z > 0) is forward
    Real t_start = 0;          // first mark at a forward crossing with t* >= t_start
    Real r_min = 0;            // samples closer to the axis are skipped
    std::uint64_t flagged = 0; // segments through the axis (no change of C)
    std::uint64_t forward = 0, backward = 0;

    /// Feeds one sample; completed cycles are appended to out.
    void add(CycleState& s, std::int64_t id, Real t, Real x, Real y, Real z,
             std::vector<Cycle>& out) {
        if (x * x + y * y < r_min * r_min) return;
        if (!s.has) {
            s.has = true;
            s.q = quadrant(x, y);
            s.t = t;
            s.x = x;
            s.y = y;
            s.z = z;
            return;
        }
        // crossings of the lines x = 0 and y = 0 at parameters lambda in [0, 1]
        std::array<Real, 2> lam{};
        int nl = 0;
        auto sgn = [](Real v) { return (v > 0) - (v < 0); };
        if (sgn(s.x) != sgn(x)) lam[static_cast<std::size_t>(nl++)] = s.x / (s.x - x);
        if (sgn(s.y) != sgn(y)) lam[static_cast<std::size_t>(nl++)] = s.y / (s.y - y);
        if (nl == 2 && lam[1] < lam[0]) std::swap(lam[0], lam[1]);
        if (nl == 2 && lam[1] == lam[0]) nl = 1; // through the axis: one event
        for (int k = 0; k < nl; ++k) {
            const Real l = std::clamp(lam[static_cast<std::size_t>(k)], 0.0, 1.0);
            const Real next = k + 1 < nl ? lam[static_cast<std::size_t>(k + 1)] : 1.0;
            int q2;
            if (l >= 1.0)
                q2 = quadrant(x, y);
            else {
                const Real m = 0.5 * (l + next);
                q2 = quadrant(s.x + m * (x - s.x), s.y + m * (y - s.y));
            }
            if (q2 == s.q) continue;
            const int d = (q2 - s.q + 4) % 4;
            const Real ts = s.t + l * (t - s.t), zs = s.z + l * (z - s.z);
            s.q = q2;
            if (d == 2) {
                ++flagged;
                continue;
            }
            const bool fwd = d == (sign > 0 ? 1 : 3);
            if (!fwd) {
                --s.count;
                ++backward;
                continue;
            }
            ++s.count;
            ++forward;
            if (!s.started) {
                if (ts >= t_start) {
                    s.started = true;
                    s.next = s.count + 4;
                    s.t_mark = ts;
                    s.z_mark = zs;
                }
            } else if (s.count == s.next) {
                out.push_back({id, s.t_mark, ts, zs - s.z_mark});
                s.t_mark = ts;
                s.z_mark = zs;
                s.next += 4;
            }
        }
        s.t = t;
        s.x = x;
        s.y = y;
        s.z = z;
    }
};

struct CycleStats {
    std::size_t cycles = 0, particles_with_cycle = 0;
    Real mean = NAN, median = NAN, sd = NAN; // s
};
inline CycleStats cycle_stats(const std::vector<Cycle>& c) {
    CycleStats s;
    s.cycles = c.size();
    if (c.empty()) return s;
    std::vector<Real> d(c.size());
    std::vector<std::int64_t> ids(c.size());
    Real sum = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        d[k] = c[k].t_end - c[k].t_start;
        ids[k] = c[k].id;
        sum += d[k];
    }
    s.mean = sum / static_cast<Real>(c.size());
    Real ss = 0;
    for (Real v : d) ss += (v - s.mean) * (v - s.mean);
    s.sd = c.size() > 1 ? std::sqrt(ss / static_cast<Real>(c.size() - 1)) : NAN;
    std::sort(d.begin(), d.end());
    const std::size_t n = d.size();
    s.median = n % 2 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
    std::sort(ids.begin(), ids.end());
    s.particles_with_cycle =
        static_cast<std::size_t>(std::unique(ids.begin(), ids.end()) - ids.begin());
    return s;
}

/// Cycle-based axial dispersion (section 6): D_c in m^2/cycle, the SI value with the mean cycle
/// time, and the standard error of D_c from the spread of the per-cycle terms.
struct CycleDispersion {
    std::size_t cycles = 0;
    Real mean_dz = NAN, Dc = NAN, sigma_Dc = NAN, mean_cycle_time = NAN, D_si = NAN,
         sigma_D_si = NAN;
};
inline CycleDispersion cycle_dispersion(const std::vector<Cycle>& c) {
    CycleDispersion r;
    r.cycles = c.size();
    if (c.empty()) return r;
    const Real n = static_cast<Real>(c.size());
    Real sz = 0, st = 0;
    for (const auto& k : c) {
        sz += k.dz;
        st += k.t_end - k.t_start;
    }
    r.mean_dz = sz / n;
    r.mean_cycle_time = st / n;
    Real s = 0, s2 = 0;
    for (const auto& k : c) {
        const Real e = 0.5 * (k.dz - r.mean_dz) * (k.dz - r.mean_dz);
        s += e;
        s2 += e * e;
    }
    r.Dc = s / n;
    r.sigma_Dc = c.size() > 1 ? std::sqrt(std::max(0.0, s2 / n - r.Dc * r.Dc) / (n - 1)) : NAN;
    r.D_si = r.Dc / r.mean_cycle_time;
    r.sigma_D_si = r.sigma_Dc / r.mean_cycle_time;
    return r;
}

/// Gaussian coarse graining in the xy plane, z integrated out (section 4): a square grid of
/// cells x cells centres on [-R, R]^2, kernel width w cut at 3w, fields divided by L.
class CgGrid {
public:
    CgGrid() = default;
    CgGrid(int cells, Real R, Real w, Real L) : n_(cells), R_(R), w_(w), L_(L) {
        h_ = 2 * R / cells;
        const std::size_t nc = static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells);
        rho_.assign(nc, 0);
        phi_.assign(nc, 0);
        px_.assign(nc, 0);
        py_.assign(nc, 0);
        norm_ = 1 / (2 * std::numbers::pi * w * w * (1 - std::exp(-4.5)));
    }
    int cells() const { return n_; }
    Real cell_size() const { return h_; }
    Real centre(int i) const { return -R_ + (i + 0.5) * h_; }
    std::size_t snapshots() const { return K_; }

    void begin_snapshot() { ++K_; }
    /// One particle of the current snapshot: position, mass, volume, velocity.
    void add(Real x, Real y, Real m, Real V, Real vx, Real vy) {
        const Real cut = 3 * w_;
        const int i0 = std::max(0, static_cast<int>(std::floor((x - cut + R_) / h_ - 0.5)));
        const int i1 = std::min(n_ - 1, static_cast<int>(std::ceil((x + cut + R_) / h_ - 0.5)));
        const int j0 = std::max(0, static_cast<int>(std::floor((y - cut + R_) / h_ - 0.5)));
        const int j1 = std::min(n_ - 1, static_cast<int>(std::ceil((y + cut + R_) / h_ - 0.5)));
        const Real inv2w2 = 1 / (2 * w_ * w_), c2 = cut * cut;
        for (int i = i0; i <= i1; ++i) {
            const Real dx = centre(i) - x;
            for (int j = j0; j <= j1; ++j) {
                const Real dy = centre(j) - y, d2 = dx * dx + dy * dy;
                if (d2 >= c2) continue;
                const Real W = norm_ * std::exp(-d2 * inv2w2) / L_;
                const std::size_t c = idx(i, j);
                rho_[c] += m * W;
                phi_[c] += V * W;
                px_[c] += m * vx * W;
                py_[c] += m * vy * W;
            }
        }
    }
    std::size_t idx(int i, int j) const {
        return static_cast<std::size_t>(j) * static_cast<std::size_t>(n_) +
               static_cast<std::size_t>(i);
    }
    /// Time averages (sums / K); row j, column i is the cell at (centre(i), centre(j)).
    Real rho(std::size_t c) const { return K_ ? rho_[c] / static_cast<Real>(K_) : NAN; }
    Real phi(std::size_t c) const { return K_ ? phi_[c] / static_cast<Real>(K_) : NAN; }
    Real px(std::size_t c) const { return K_ ? px_[c] / static_cast<Real>(K_) : NAN; }
    Real py(std::size_t c) const { return K_ ? py_[c] / static_cast<Real>(K_) : NAN; }

    /// Mass-weighted mean angular velocity over the cells with r >= r_ex (never divides by rho).
    Real mean_omega(Real r_ex) const {
        Real num = 0, den = 0;
        for (int j = 0; j < n_; ++j)
            for (int i = 0; i < n_; ++i) {
                const Real x = centre(i), y = centre(j), r = std::hypot(x, y);
                if (r < r_ex) continue;
                const std::size_t c = idx(i, j);
                num += (x * py(c) - y * px(c)) / (r * r);
                den += rho(c);
            }
        return den > 0 ? num / den : NAN;
    }
    /// Total mass represented by the time-averaged density field: sum rho dA L.
    Real total_mass() const {
        Real s = 0;
        for (std::size_t c = 0; c < rho_.size(); ++c) s += rho(c);
        return s * h_ * h_ * L_;
    }

    /// The checkpoint fields (gmix/io/state_fields.hpp).
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("n", s.n_);
        io("R", s.R_);
        io("w", s.w_);
        io("L", s.L_);
        io("h", s.h_);
        io("norm", s.norm_);
        io("snapshots", s.K_);
        io("rho", s.rho_);
        io("phi", s.phi_);
        io("px", s.px_);
        io("py", s.py_);
    }

private:
    int n_ = 0;
    Real R_ = 0, w_ = 0, L_ = 0, h_ = 0, norm_ = 0;
    std::size_t K_ = 0;
    std::vector<Real> rho_, phi_, px_, py_;
};

/// Kernel-free cross-check: sum over snapshots and particles of m (x v_y - y v_x) / r^2,
/// divided by K sum m.
struct ParticleOmega {
    Real num = 0, mass = 0;
    void add(Real x, Real y, Real m, Real vx, Real vy) {
        const Real r2 = x * x + y * y;
        if (r2 > 0) num += m * (x * vy - y * vx) / r2;
        mass += m;
    }
    Real value() const { return mass > 0 ? num / mass : NAN; }
};

/// Einstein axial dispersion (section 5) from tracks z[i * samples + k] sampled every dt_s.
struct EinsteinPoint {
    Real dt = NAN; // lag (s)
    std::size_t windows = 0;
    Real mean_dz = NAN;          // m
    Real msd = NAN;              // MSD_c, m^2 (mean removed)
    Real D = NAN, sigma_D = NAN; // m^2/s, standard error from the per-particle spread
};
/// per_particle (optional): each particle's MSD at this lag (about the common mean), m^2.
inline EinsteinPoint einstein(const std::vector<float>& z, std::size_t particles,
                              std::size_t samples, Real dt_s, std::size_t lag, std::size_t stride,
                              std::vector<double>* per_particle = nullptr) {
    EinsteinPoint r;
    r.dt = static_cast<Real>(lag) * dt_s;
    if (particles == 0 || lag == 0 || lag >= samples || stride == 0) return r;
    const std::size_t nt = (samples - 1 - lag) / stride + 1;
    r.windows = nt;
    std::vector<double> s1(particles, 0), s2(particles, 0);
    double tot = 0;
    for (std::size_t i = 0; i < particles; ++i) {
        const float* zi = z.data() + i * samples;
        double a = 0, b = 0;
        for (std::size_t j = 0; j < nt; ++j) {
            const double d = static_cast<double>(zi[j * stride + lag]) - zi[j * stride];
            a += d;
            b += d * d;
        }
        s1[i] = a;
        s2[i] = b;
        tot += a;
    }
    const double N = static_cast<double>(nt) * static_cast<double>(particles);
    const double mu = tot / N;
    double sumD = 0, sumD2 = 0;
    if (per_particle) per_particle->resize(particles);
    for (std::size_t i = 0; i < particles; ++i) {
        const double msd_i =
            (s2[i] - 2 * mu * s1[i] + static_cast<double>(nt) * mu * mu) / static_cast<double>(nt);
        if (per_particle) (*per_particle)[i] = msd_i;
        const double Di = msd_i / (2 * r.dt);
        sumD += Di;
        sumD2 += Di * Di;
    }
    const double P = static_cast<double>(particles);
    r.mean_dz = mu;
    r.D = sumD / P;
    r.msd = 2 * r.dt * r.D;
    r.sigma_D = particles > 1 ? std::sqrt(std::max(0.0, sumD2 / P - r.D * r.D) / (P - 1)) : NAN;
    return r;
}

/// Lags of the sweep: a log grid with per_decade points from one sample to half the record,
/// rounded to whole samples, duplicates removed.
inline std::vector<std::size_t> sweep_lags(std::size_t samples, int per_decade = 20) {
    std::vector<std::size_t> lags;
    if (samples < 3) return lags;
    const Real top = static_cast<Real>(samples - 1) / 2;
    for (int k = 0;; ++k) {
        const Real l = std::pow(10.0, static_cast<Real>(k) / per_decade);
        if (l > top * (1 + 1e-12)) break;
        const auto li = static_cast<std::size_t>(std::llround(l));
        if (lags.empty() || li != lags.back()) lags.push_back(li);
    }
    return lags;
}

/// D of bounded diffusion in a box of length L fitted to the MSD sweep: least squares on
/// log MSD against log confined_msd(dt, D, L) over the lags in [lo, hi] (relative residuals, so
/// every decade of dt counts alike). msd_i[l][i] is particle i's MSD at lag dts[l]. The standard
/// error is a delete-one-group jackknife over `groups` groups of particles (the sweep points are
/// correlated, so the fit's own sigma would be too small).
struct ConfinedFit {
    Real D = NAN, sigma_D = NAN;
    std::size_t points = 0;
    fit::Status status = fit::Status::failed;
};
inline ConfinedFit confined_fit(const std::vector<Real>& dts,
                                const std::vector<std::vector<double>>& msd_i, Real L, Real lo,
                                Real hi, Real D0, std::size_t groups = 20) {
    ConfinedFit out;
    std::vector<std::size_t> use;
    for (std::size_t l = 0; l < dts.size(); ++l)
        if (dts[l] >= lo * (1 - 1e-9) && dts[l] <= hi * (1 + 1e-9) && !msd_i[l].empty())
            use.push_back(l);
    out.points = use.size();
    if (use.empty()) return out;
    const std::size_t P = msd_i[use.front()].size();
    if (P < 2) return out;
    groups = std::clamp<std::size_t>(groups, 2, P);
    auto f = [L](Real x, Real p) { return std::log(fit::confined_msd(x, std::pow(10.0, p), L)); };
    auto df = [f](Real x, Real p) { return (f(x, p + 1e-6) - f(x, p - 1e-6)) / 2e-6; };
    const Real p0 = std::log10(std::isfinite(D0) && D0 > 0 ? D0 : 1e-5);
    // skip = groups: all particles; else leave out the particles i with i % groups == skip
    auto fit_without = [&](std::size_t skip, fit::Status* st) {
        std::vector<Real> x, y;
        for (std::size_t l : use) {
            double sum = 0;
            std::size_t n = 0;
            for (std::size_t i = 0; i < P; ++i)
                if (i % groups != skip) {
                    sum += msd_i[l][i];
                    ++n;
                }
            const Real m = n ? sum / static_cast<double>(n) : 0;
            if (m > 0) {
                x.push_back(dts[l]);
                y.push_back(std::log(m));
            }
        }
        const fit::OneParameterFit c = fit::fit_one_parameter(f, df, x, y, p0);
        if (st) *st = c.status;
        return c.status == fit::Status::failed ? NAN : std::pow(10.0, c.p);
    };
    out.D = fit_without(groups, &out.status);
    if (!std::isfinite(out.D)) return out;
    double s = 0, mean = 0;
    std::vector<Real> Dg(groups);
    for (std::size_t g = 0; g < groups; ++g) mean += (Dg[g] = fit_without(g, nullptr));
    mean /= static_cast<double>(groups);
    for (Real d : Dg) s += (d - mean) * (d - mean);
    out.sigma_D = std::sqrt(static_cast<double>(groups - 1) / static_cast<double>(groups) * s);
    return out;
}

/// Volume-weighted quantile of the diameters (e.g. d_v75).
inline Real volume_quantile_diameter(const std::vector<Real>& radius, Real q) {
    std::vector<std::size_t> idx(radius.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return radius[a] < radius[b]; });
    Real tot = 0;
    for (Real r : radius) tot += r * r * r;
    Real acc = 0;
    for (std::size_t i : idx) {
        acc += radius[i] * radius[i] * radius[i];
        if (acc >= q * tot) return 2 * radius[i];
    }
    return radius.empty() ? NAN : 2 * radius[idx.back()];
}

} // namespace gmix::transport
