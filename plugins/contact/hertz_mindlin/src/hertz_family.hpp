#pragma once
// The Hertz-Mindlin-rolling family: configuration parsing and the per-contact laws as pure
// functions, used by the law structs of the hertz_mindlin plugin (and by its unit tests).
#include "hm_lanes.hpp"

#include <gmix/contact/law.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace gmix::hm {

// ---------------------------------------------------------------------------- configuration

// the keys that also take per-pair values, each declared once
inline const LawKey kRestitution{"restitution", 0.5, in_range_open_lo(0, 1),
                                 "coefficient of restitution", "restitution of this pair"};
inline const LawKey kMuS{"mu_s", 0.8, ge(0), "Coulomb sliding friction coefficient",
                         "sliding friction of this pair"};
inline const LawKey kMuR{"mu_r", 0.4, ge(0), "rolling friction coefficient",
                         "rolling friction of this pair"};

struct Material {
    Real E = 1.325e9, G = 4e8, nu = 0.25;
};

struct HertzConfig {
    Material base;
    std::string mode;
    Real kappa = 1e-3;
    Real e = 0.5;
    bool clamp = false;
    struct Mat {
        std::string species;
        Material m;
        std::string where;
    };
    std::vector<Mat> materials;
    std::vector<PairOverride> pairs;
};

inline HertzConfig parse_hertz(Params& p) {
    HertzConfig c;
    c.base.E = p.get<Real>("E", 1.325e9, gt(0), "Young's modulus before scaling (Pa)");
    c.base.G = p.get<Real>("G", 4e8, gt(0), "shear modulus before scaling (Pa)");
    c.base.nu = p.get<Real>("nu", 0.25, Bound{Bound::Kind::range, -0.999, 0.4999},
                            "Poisson ratio (used by material_with_nu, material_E_nu, Rayleigh)");
    c.mode = p.choice(
        "moduli_mode", "material_with_nu",
        {"material_with_nu", "material_E_nu", "effective_given", "implied_nu", "peer_demo_compat"},
        "how E, G, nu become E*, G* (see the hertz README)");
    c.kappa = p.get<Real>("stiffness_scale", 1e-3, gt(0),
                          "factor on E and G (stiffness reduction); density is not scaled");
    c.e = kRestitution.get(p);
    c.clamp = p.get<bool>("clamp_tensile_normal", false, any(),
                          "clamp F_n >= 0 (raises the effective restitution)");
    for (Params q : p.list("materials", "per-species moduli overriding E, G, nu")) {
        HertzConfig::Mat m;
        m.species = q.get<std::string>("species", any(), "species name");
        m.m.E = q.get<Real>("E", c.base.E, gt(0), "Young's modulus (Pa)");
        m.m.G = q.get<Real>("G", c.base.G, gt(0), "shear modulus (Pa)");
        m.m.nu = q.get<Real>("nu", c.base.nu, Bound{Bound::Kind::range, -0.999, 0.4999},
                             "Poisson ratio");
        m.where = q.where();
        c.materials.push_back(m);
    }
    return c;
}

/// Effective moduli of a pair of materials (already scaled by kappa), and the Rayleigh inputs.
struct Effective {
    Real Estar, Gstar;
};

inline Effective effective(const std::string& mode, Material a, Material b, Real kappa) {
    auto single = [&](Material m) -> Effective {
        // effective moduli of a pair of identical materials
        if (mode == "material_with_nu")
            return {m.E / (2 * (1 - m.nu * m.nu)), m.G / (2 * (2 - m.nu))};
        if (mode == "material_E_nu") {
            const Real g = m.E / (2 * (1 + m.nu));
            return {m.E / (2 * (1 - m.nu * m.nu)), g / (2 * (2 - m.nu))};
        }
        if (mode == "effective_given") return {m.E, m.G};
        const Real nu = m.E / (2 * m.G) - 1; // implied_nu, peer_demo_compat
        if (mode == "implied_nu") return {m.E / (2 * (1 - nu * nu)), m.G / (2 * (2 - nu))};
        const Real es = m.E / (2 * nu); // peer_demo_compat (non-standard; see the hertz README)
        return {es, es * (1 + nu) / 2};
    };
    Effective r;
    if (mode == "material_with_nu" || mode == "material_E_nu" || mode == "implied_nu") {
        // general two-material forms: 1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j, 1/G* = (2-nu_i)/G_i +
        // ...
        auto nu_of = [&](Material m) { return mode == "implied_nu" ? m.E / (2 * m.G) - 1 : m.nu; };
        auto g_of = [&](Material m) {
            return mode == "material_E_nu" ? m.E / (2 * (1 + m.nu)) : m.G;
        };
        const Real na = nu_of(a), nb = nu_of(b);
        r.Estar = 1.0 / ((1 - na * na) / a.E + (1 - nb * nb) / b.E);
        r.Gstar = 1.0 / ((2 - na) / g_of(a) + (2 - nb) / g_of(b));
    } else {
        const Effective ea = single(a), eb = single(b); // harmonic mean of the pair values
        r.Estar = 2.0 / (1.0 / ea.Estar + 1.0 / eb.Estar);
        r.Gstar = 2.0 / (1.0 / ea.Gstar + 1.0 / eb.Gstar);
    }
    r.Estar *= kappa;
    r.Gstar *= kappa;
    return r;
}

/// Per-species material after the overrides.
inline std::vector<Material> species_materials(const HertzConfig& c, const BindContext& ctx) {
    std::vector<Material> m(ctx.n_species(), c.base);
    for (const auto& o : c.materials) {
        const int s = ctx.species_id(o.species);
        if (s < 0)
            throw ConfigError(
                fmt::format("unknown species '{}' in materials in {}", o.species, o.where));
        m[static_cast<std::size_t>(s)] = o.m;
    }
    return m;
}

/// Poisson ratio and shear modulus the Rayleigh formula uses for a material in this mode.
inline std::pair<Real, Real> rayleigh_nu_g(const std::string& mode, const Material& m) {
    if (mode == "implied_nu" || mode == "peer_demo_compat") return {m.E / (2 * m.G) - 1, m.G};
    if (mode == "material_E_nu") return {m.nu, m.E / (2 * (1 + m.nu))};
    return {m.nu, m.G};
}

inline Real beta_of(Real e) {
    return restitution_beta(e);
}

struct MindlinConfig {
    Real mu = 0.8, ct = 1.0;
    bool damping = true;
    bool total_test = false;
    bool rescale = true;
};

inline const char* kCoulombDoc =
    "spring: the spring force alone is compared with mu max(F_n, 0), the dashpot is dropped "
    "while sliding and the spring keeps the elastic part xi = -F/k (LIGGGHTS, MercuryDPM); "
    "total: the trial spring + dashpot force is compared with mu |F_n| and the spring is reset "
    "to -(F + gamma v)/k (stores the dashpot force; delivers less than the Coulomb impulse)";

inline MindlinConfig parse_mindlin(Params& p) {
    MindlinConfig c;
    c.mu = kMuS.get(p);
    c.ct = p.get<Real>("tangential_stiffness_factor", 1.0, gt(0),
                       "c_t on the spring 8 G* sqrt(R* delta) (MercuryDPM Mindlin: 2/3)");
    c.damping = p.get<bool>("tangential_damping", true, any(), "tangential dashpot");
    c.total_test = p.choice("coulomb_test", "spring", {"spring", "total"}, kCoulombDoc) == "total";
    c.rescale = p.choice("history_rotation", "project_rescale", {"project_rescale", "project"},
                         "spring update into the current tangent plane") == "project_rescale";
    return c;
}

struct RollingConfig {
    Real mu_r = 0.4, fr = 1.0;
    bool two_rstar = false;
    bool total_test = false;
};

/// The rolling law's keys. prefix is "" in the rolling plugin and "rolling_" where the keys
/// share a block with mindlin's (the fused law), so that both Coulomb tests can be chosen.
inline RollingConfig parse_rolling(Params& p, bool fused = false) {
    RollingConfig c;
    c.mu_r = kMuR.get(p);
    c.fr = p.get<Real>("rolling_damping_factor", 1.0, ge(0), "f_r on the rolling dashpot (0: off)");
    c.two_rstar = p.choice("rolling_lever", "Rstar", {"Rstar", "2Rstar"},
                           "rolling lever: R* (MercuryDPM since 2021) or 2 R*") == "2Rstar";
    c.total_test =
        p.choice(fused ? "rolling_coulomb_test" : "coulomb_test", "spring", {"spring", "total"},
                 "the rolling cap mu_r max(F_n, 0) on the spring alone (spring) or "
                 "on spring + dashpot with the reset storing the dashpot (total)") == "total";
    return c;
}

// ---------------------------------------------------------------------------- per-contact laws

/// Hertz normal force with restitution damping, given s = sqrt(R* delta). Returns F_n.
inline Real hertz_normal_root(Real Estar, Real beta, bool clamp, Real delta, Real s, Real mstar,
                              Real vn) {
    return lane::hertz_normal(lanes::Lane1{}, clamp, Estar, damp_factor(beta, 2 * Estar), delta, s,
                              std::sqrt(s * mstar), vn);
}

/// The same from R*; sets s = sqrt(R* delta) for the other slots.
inline Real hertz_normal(Real Estar, Real beta, bool clamp, Real delta, Real rstar, Real mstar,
                         Real vn, Real& s) {
    s = std::sqrt(rstar * delta);
    return hertz_normal_root(Estar, beta, clamp, delta, s, mstar, vn);
}

inline Real hertz_energy(Real Estar, Real delta, Real rstar) {
    return (8.0 / 15.0) * Estar * std::sqrt(rstar) * std::pow(delta, 2.5);
}

/// Tangential force on i; updates the spring xi (the lane law on one contact).
inline Vec3 mindlin_force(const MindlinConfig& c, Real mu, Real Gstar, Real beta, Vec3& xi,
                          const Vec3& n, const Vec3& vt, Real s, Real mstar, Real fn, Real dt) {
    lanes::V3<Real> x = lanes::v3(xi);
    const lanes::V3<Real> f =
        lane::mindlin(lanes::Lane1{}, c.total_test, c.damping, c.rescale, c.ct, mu, Gstar,
                      damp_factor(beta, 8 * Gstar), x, lanes::v3(n), lanes::v3(vt), s,
                      std::sqrt(s * mstar), fn, dt);
    xi = lanes::vec3(x);
    return lanes::vec3(f);
}

/// Rolling resistance: the torque on i (-torque on j); updates xi_r.
inline Vec3 rolling_torque(const RollingConfig& c, Real mu_r, Real Gstar, Real beta, Vec3& xr,
                           const Vec3& n, const Vec3& wrel, Real rstar, Real s, Real mstar, Real fn,
                           Real dt) {
    lanes::V3<Real> x = lanes::v3(xr);
    const lanes::V3<Real> t =
        lane::rolling(lanes::Lane1{}, c.total_test, c.two_rstar ? 2 * rstar : rstar, mu_r, Gstar,
                      c.fr * damp_factor(beta, 8 * Gstar), x, lanes::v3(n), lanes::v3(wrel), s,
                      std::sqrt(s * mstar), fn, dt);
    xr = lanes::vec3(x);
    return lanes::vec3(t);
}

// ---------------------------------------------------------------------------- coupled modes

/// Frequency of the fastest coupled tangential-rolling-rotation mode over that of the normal
/// mode, for stiffnesses k_t = kt k_n and k_r = kr k_n (all three scale with sqrt(R* delta), so
/// the ratio does not depend on the overlap); lever2 = (rolling lever / R*)^2. Solid spheres
/// (I = 2/5 m R^2). Wall: translation x and rolling y = R theta, M = diag(m, 2m/5), K = [[k_t,
/// k_t], [k_t, k_t + lever2 k_r]] against k_n / m. Equal pair (R* = R/2, m* = m/2): the slip
/// mode (relative translation and both spins) has omega^2 = 7 k_t / m, the counter-rotation
/// mode 5/4 lever2 k_r / m, against the normal 2 k_n / m.
inline Real coupled_ratio(Real kt, Real kr, Real lever2, bool wall) {
    if (wall) {
        const Real a = kt, b = kt, c = 2.5 * kt, d = 2.5 * (kt + lever2 * kr); // M^-1 K / k_n m
        const Real tr = a + d, det = a * d - b * c;
        const Real lmax = 0.5 * (tr + std::sqrt(std::max<Real>(0, tr * tr - 4 * det)));
        return std::sqrt(lmax);
    }
    const Real slip = 7 * kt, roll = 1.25 * lever2 * kr; // times k_n / m
    return std::sqrt(std::max(slip, roll) / 2);
}

// ---------------------------------------------------------------------------- bound data

/// Hertz pair tables and time scales, computed at bind.
struct HertzBound {
    std::vector<Real> Estar, Gstar, beta, e;
    std::vector<Material> mats;
    /// Rayleigh time of the smallest particle each species can have, and the Hertz collision of
    /// the lightest possible pair (and lightest particle on each wall) at speed v.
    /// kt, kr: tangential and rolling stiffness factors per pair (k_t = kt 8 G* sqrt(R* delta),
    /// k_r = kr 8 G* sqrt(R* delta); empty: no such spring), lever2 = (rolling lever / R*)^2.
    TimeScales scales(const std::vector<Real>& r_min, const std::vector<Species>& sp,
                      const std::string& mode, const std::vector<int>& wall_species, Real v,
                      const std::vector<Real>& kt = {}, const std::vector<Real>& kr = {},
                      Real lever2 = 1) const {
        TimeScales t;
        const std::size_t ns = sp.size();
        std::size_t lightest = ns;
        Real mmin = kInf;
        for (std::size_t s = 0; s < ns; ++s) {
            if (!std::isfinite(r_min[s])) continue;
            const auto [nu, g] = rayleigh_nu_g(mode, mats[s]);
            const Real tr = std::numbers::pi * r_min[s] * std::sqrt(sp[s].density / (g * kappa)) /
                            (0.1631 * nu + 0.8766);
            t.rayleigh = std::min(t.rayleigh, tr);
            const Real m = 4.0 / 3.0 * std::numbers::pi * sp[s].density * std::pow(r_min[s], 3);
            if (m < mmin) {
                mmin = m;
                lightest = s;
            }
        }
        if (lightest == ns) return t;
        const Real R = r_min[lightest];
        std::string coupled_what;
        Real coupled_ratio_seen = 0;
        auto hertz = [&](Real ms, Real rs, Real es, const char* what, std::size_t q, bool wall) {
            const Real th = 2.868 * std::pow(ms * ms / (rs * es * es * v), 0.2);
            const Real dm = std::pow(15 * ms * v * v / (16 * es * std::sqrt(rs)), 0.4);
            if (!kt.empty() || !kr.empty()) {
                // k_n = 2 E* sqrt(R* delta) (the tangent normal stiffness), k = 8 G* sqrt(..)
                const Real g = 4 * Gstar[q] / Estar[q];
                const Real ratio = coupled_ratio(kt.empty() ? 0 : kt[q] * g,
                                                 kr.empty() ? 0 : kr[q] * g, lever2, wall);
                const Real wn = std::sqrt(2 * es * std::sqrt(rs * dm) / ms); // at peak overlap
                if (ratio * wn > t.coupled_omega) {
                    t.coupled_omega = ratio * wn;
                    coupled_ratio_seen = ratio;
                    coupled_what = what;
                }
            }
            if (th < t.collision) {
                t.collision = th;
                t.overlap_ratio = dm / rs;
                t.detail = fmt::format(
                    "hertz: Rayleigh time {:.4g} s (R_min = {:.4g} m); shortest collision ({}) "
                    "t_H = {:.4g} s, peak overlap {:.3g} R* at {:.3g} m/s",
                    t.rayleigh, R, what, th, dm / rs, v);
            }
        };
        hertz(0.5 * mmin, 0.5 * R, Estar[lightest * ns + lightest], "two smallest particles",
              lightest * ns + lightest, false);
        for (int ws : wall_species)
            hertz(mmin, R, Estar[lightest * ns + static_cast<std::size_t>(ws)],
                  "smallest particle on a wall", lightest * ns + static_cast<std::size_t>(ws),
                  true);
        if (t.coupled_omega > 0)
            t.detail += fmt::format("; coupled tangential/rolling/rotation mode ({}): {:.3g} x "
                                    "the normal frequency at peak overlap, omega = {:.4g} rad/s",
                                    coupled_what, coupled_ratio_seen, t.coupled_omega);
        return t;
    }
    Real kappa = 1e-3;
};

inline HertzBound bind_hertz(const HertzConfig& c, const BindContext& ctx) {
    HertzBound h;
    h.kappa = c.kappa;
    h.mats = species_materials(c, ctx);
    const std::size_t ns = ctx.n_species();
    h.e = pair_table(ctx, c.e, c.pairs, kRestitution);
    h.Estar.resize(ns * ns);
    h.Gstar.resize(ns * ns);
    h.beta.resize(ns * ns);
    for (std::size_t a = 0; a < ns; ++a)
        for (std::size_t b = 0; b < ns; ++b) {
            const Effective ef = effective(c.mode, h.mats[a], h.mats[b], c.kappa);
            h.Estar[a * ns + b] = ef.Estar;
            h.Gstar[a * ns + b] = ef.Gstar;
            h.beta[a * ns + b] = beta_of(h.e[a * ns + b]);
        }
    return h;
}

inline std::string hertz_report(const HertzConfig& c, const HertzBound& h) {
    const Material& m = h.mats.front();
    const auto [nu, g] = rayleigh_nu_g(c.mode, m);
    std::string r = fmt::format("  hertz: moduli_mode {}, stiffness_scale {}, E* = {:.6g} Pa, G* = "
                                "{:.6g} Pa, k_t/k_n = 4G*/E* = {:.4g}, nu = {:.4g}, e = {}{}",
                                c.mode, c.kappa, h.Estar.front(), h.Gstar.front(),
                                4 * h.Gstar.front() / h.Estar.front(), nu, c.e,
                                c.clamp ? ", tensile clamp on" : "");
    if (c.mode == "peer_demo_compat")
        r +=
            "\n  hertz: WARNING moduli_mode peer_demo_compat uses non-standard formulas (E* = E/(2 "
            "nu), G* = E*(1+nu)/2 with nu = E/(2G)-1); it reproduces a MercuryDPM demo, it is "
            "not a physical choice";
    (void)g;
    return r;
}

} // namespace gmix::hm
