// linear_spring_dashpot: two composed laws (gmix/contact/law.hpp), called in one pass:
//   linear_normal      linear normal spring-dashpot, damping from the restitution coefficient;
//                      publishes the per-pair tables linear_kn and restitution_beta
//   linear_tangential  linear tangential spring with history and a Coulomb cap on the total
//                      force (the kernel's history-spring update); off when every mu_s is 0
#include <gmix/contact/lanes.hpp>
#include <gmix/contact/law.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

namespace {
using namespace gmix;

// the keys that also take per-pair values, each declared once
const LawKey kRestitution{"restitution", 0.5, in_range_open_lo(0, 1), "coefficient of restitution",
                          "restitution of this pair"};
const LawKey kMuS{"mu_s", 0.5, ge(0),
                  "Coulomb sliding friction; 0: frictionless, no tangential history and no "
                  "rotation",
                  "sliding friction of this pair"};

struct LinearNormal {
    static constexpr const char* name = "linear_normal";
    static constexpr unsigned slots = slot_normal;
    static std::vector<PairKey> pair_keys() { return {kRestitution.pair()}; }

    LinearNormal(Params& p, const LawSetup& s) : setup(s) {
        kn = p.maybe<Real>("kn", gt(0), "normal stiffness (N/m); or give tc_ref");
        tc_ref = p.maybe<Real>("tc_ref", gt(0),
                               "collision time (s) of the reference pair; sets kn = "
                               "m*_ref (pi^2 + ln^2 e) / tc_ref^2");
        ref_radius = p.get<Real>("reference_radius", 0.0, ge(0),
                                 "radius of the reference pair (m); 0: median particle radius");
        e = kRestitution.get(p);
        if (!p.describing() && kn.has_value() == tc_ref.has_value())
            p.fail("give exactly one of 'kn' (N/m) or 'tc_ref' (s)");
    }
    void declare(Requirements& r) const {
        r.provide_pair_table("linear_kn");
        r.provide_pair_table("restitution_beta");
    }
    void bind(const BindContext& ctx) {
        const std::size_t ns = ctx.n_species();
        Real r_ref = ref_radius; // the reference pair
        if (r_ref <= 0) {
            std::vector<Real> r = *ctx.planned_radius;
            std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2),
                             r.end());
            r_ref = r.empty() ? 0 : r[r.size() / 2];
        }
        Real rho = (*ctx.species)[0].density;
        if (!ctx.planned_species->empty())
            rho = (*ctx.species)[static_cast<std::size_t>(ctx.planned_species->front())].density;
        const Real m_ref = 4.0 / 3.0 * std::numbers::pi * rho * r_ref * r_ref * r_ref;
        const Real l = std::log(e);
        k = kn ? *kn
               : 0.5 * m_ref * (std::numbers::pi * std::numbers::pi + l * l) / (*tc_ref * *tc_ref);
        beta = pair_table(ctx, e, *setup.pairs, kRestitution);
        for (Real& b : beta) b = restitution_beta(b);
        ctx.publish_pair_table("linear_kn", std::vector<Real>(ns * ns, k));
        ctx.publish_pair_table("restitution_beta", beta);
        // shortest collision time: lightest possible pair (two smallest particles), undamped
        Real mmin = kInf;
        for (std::size_t s = 0; s < ns; ++s)
            if (std::isfinite((*ctx.species_r_min)[s]))
                mmin = std::min(mmin, 4.0 / 3.0 * std::numbers::pi * (*ctx.species)[s].density *
                                          std::pow((*ctx.species_r_min)[s], 3));
        tc_min = std::isfinite(mmin) ? std::numbers::pi * std::sqrt(0.5 * mmin / k) : kInf;
        m_light = 0.5 * mmin;
        r_min = kInf;
        for (Real r : *ctx.species_r_min) r_min = std::min(r_min, r);
    }
    void force(ContactBatch& b, const Contact& c) const {
        const Real gn = -2.0 * beta[c.pair] * std::sqrt(k * b.mstar[c.k]);
        b.fn[c.k] += k * b.overlap[c.k] - gn * b.vn[c.k];
    }
    Real energy(const ContactBatch& b, const Contact& c) const {
        return 0.5 * k * b.overlap[c.k] * b.overlap[c.k];
    }
    TimeScales time_scales(Real v_ref) const {
        TimeScales t;
        t.collision = tc_min; // independent of the impact speed
        // peak overlap of the lightest pair at v_ref: v sqrt(m*/kn), relative to R* = r_min / 2
        t.overlap_ratio = v_ref * std::sqrt(m_light / k) / (0.5 * r_min);
        return t;
    }
    std::string report() const {
        return fmt::format("  linear_normal: kn = {:.6g} N/m, e = {}, shortest collision {:.4g} s",
                           k, e, tc_min);
    }

    LawSetup setup;
    std::optional<Real> kn, tc_ref;
    Real ref_radius = 0, e = 0.5;
    Real k = 0, tc_min = kInf, m_light = 0, r_min = 1;
    std::vector<Real> beta;
};

struct LinearTangential {
    static constexpr const char* name = "linear_tangential";
    static constexpr unsigned slots = slot_tangential;
    static constexpr const char* no_time_scales =
        "linear_tangential: the tangential spring is kt_over_kn times the normal one";
    static std::vector<PairKey> pair_keys() { return {kMuS.pair()}; }

    LinearTangential(Params& p, const LawSetup& s) : setup(s) {
        mu = kMuS.get(p);
        ratio = p.get<Real>("kt_over_kn", 2.0 / 7.0, ge(0), "tangential/normal stiffness ratio");
        damping = p.get<bool>("tangential_damping", true, any(),
                              "tangential dashpot gamma_t = kt_over_kn * gamma_n");
        rescale = p.choice("history_rotation", "project_rescale", {"project_rescale", "project"},
                           "tangential spring update into the current tangent plane") ==
                  "project_rescale";
    }
    /// Off (no slot, no history, no rotation) when no pair has friction.
    bool active() const { return mu > 0 || any_pair_positive(*setup.pairs, kMuS); }
    void declare(Requirements& r) const {
        r.need_rotation();
        r.add_history("lsd_tangential_spring", 3);
        r.need_pair_table("linear_kn");
        r.need_pair_table("restitution_beta");
    }
    void bind(const BindContext& ctx) {
        kn = ctx.pair_table("linear_kn");
        beta = ctx.pair_table("restitution_beta");
        mus = pair_table(ctx, mu, *setup.pairs, kMuS);
        hist = ctx.history_id("lsd_tangential_spring");
    }
    void force(ContactBatch& b, const Contact& c) const {
        using namespace gmix::lanes;
        const std::size_t k = c.k, q = c.pair;
        Vec3& s = reinterpret_cast<Vec3*>(b.history[hist])[b.row[k]];
        const Real gn = -2.0 * beta[q] * std::sqrt(kn[q] * b.mstar[k]);
        const Real kt = ratio * kn[q];
        const V3<Real> n = v3(b.normal[k]), vt = v3(b.vt[k]);
        V3<Real> x = rotate_into_plane(Lane1{}, v3(s), n, rescale);
        x = x + scale(b.dt, vt);
        const V3<Real> f =
            coulomb_spring(Lane1{}, true, kt, damping ? ratio * gn : 0.0, mus[q], b.fn[k], x, vt);
        const bool live = kt > 0 && mus[q] > 0 && b.fn[k] != 0;
        s = live ? vec3(x) : Vec3::Zero();
        if (live) b.ft[k] += vec3(f);
    }
    Real energy(const ContactBatch& b, const Contact& c) const {
        const Vec3* xi = reinterpret_cast<const Vec3*>(b.history[hist]);
        return 0.5 * ratio * kn[c.pair] * xi[b.row[c.k]].squaredNorm();
    }
    std::string report() const {
        return fmt::format("  linear_tangential: kt = {:.6g} kn, mu_s = {}, damping {}, {}", ratio,
                           mu, damping ? "on" : "off", rescale ? "project_rescale" : "project");
    }

    LawSetup setup;
    Real mu = 0.5, ratio = 2.0 / 7.0;
    bool damping = true, rescale = true;
    std::vector<Real> kn, beta, mus;
    int hist = -1;
};

} // namespace

GMIX_PLUGIN("linear_spring_dashpot", "0.2.0",
            GMIX_LAWS("linear_spring_dashpot",
                      "linear spring-dashpot normal force with restitution damping, linear "
                      "tangential spring with Coulomb cap",
                      LinearNormal, LinearTangential))
