// linear_spring_dashpot: linear normal spring-dashpot with damping from the restitution
// coefficient, and (when mu_s > 0) a linear tangential spring with history and a Coulomb cap
// (tangential part as in mindlin).
#include <gmix/core/exact_sum.hpp>
#include <gmix/plugin/plugin.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace {

using namespace gmix;

struct PairParams {
    Real kn = 0, kt = 0;
    Real beta = 0; // ln e / sqrt(ln^2 e + pi^2)
    Real mu = 0;
    Real e = 1;
};

class LinearSpringDashpot final : public ContactModel {
public:
    static constexpr unsigned kSlots = slot_normal | slot_tangential;
    explicit LinearSpringDashpot(Params& p) {
        kn_ = p.maybe<Real>("kn", gt(0), "normal stiffness (N/m); or give tc_ref");
        tc_ref_ = p.maybe<Real>("tc_ref", gt(0),
                                "collision time (s) of the reference pair; sets kn = "
                                "m*_ref (pi^2 + ln^2 e) / tc_ref^2");
        ref_radius_ = p.get<Real>("reference_radius", 0.0, ge(0),
                                  "radius of the reference pair (m); 0: median particle radius");
        e_ = p.get<Real>("restitution", 0.5, in_range_open_lo(0, 1), "coefficient of restitution");
        mu_ = p.get<Real>("mu_s", 0.5, ge(0),
                          "Coulomb sliding friction; 0: frictionless, no "
                          "tangential history and no rotation");
        kt_ratio_ =
            p.get<Real>("kt_over_kn", 2.0 / 7.0, ge(0), "tangential/normal stiffness ratio");
        tdamp_ = p.get<bool>("tangential_damping", true, any(),
                             "tangential dashpot gamma_t = kt_over_kn * gamma_n");
        rotation_mode_ =
            p.choice("history_rotation", "project_rescale", {"project_rescale", "project"},
                     "tangential spring update into the current tangent plane");
        for (Params q : p.list("pairs", "per species-pair overrides")) {
            Override o;
            o.species = q.get<std::vector<std::string>>("species", any(), "[species_a, species_b]");
            if (!q.describing() && o.species.size() != 2)
                q.fail_key("species", "expected two species names [a, b]");
            o.e = q.maybe<Real>("restitution", in_range_open_lo(0, 1), "restitution of this pair");
            o.mu = q.maybe<Real>("mu_s", ge(0), "sliding friction of this pair");
            o.where = q.where();
            overrides_.push_back(o);
        }
        if (!p.describing()) {
            if (kn_.has_value() == tc_ref_.has_value())
                p.fail("give exactly one of 'kn' (N/m) or 'tc_ref' (s)");
        }
        bool any_mu = mu_ > 0;
        for (const auto& o : overrides_)
            if (o.mu && *o.mu > 0) any_mu = true;
        tangential_ = any_mu;
    }

    unsigned slots() const override { return slot_normal | (tangential_ ? slot_tangential : 0u); }

    void declare(Requirements& r) const override {
        if (tangential_) {
            r.need_rotation();
            r.add_history("lsd_tangential_spring", 3);
        }
    }

    void bind(const BindContext& ctx) override {
        const std::size_t ns = ctx.n_species();
        ns_ = static_cast<int>(ns);
        // reference pair and stiffness
        Real r_ref = ref_radius_;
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
        const Real l = std::log(e_);
        kn_value_ = kn_ ? *kn_
                        : 0.5 * m_ref * (std::numbers::pi * std::numbers::pi + l * l) /
                              (*tc_ref_ * *tc_ref_);
        table_.assign(ns * ns, {});
        for (std::size_t a = 0; a < ns; ++a)
            for (std::size_t b = 0; b < ns; ++b) {
                PairParams q;
                q.kn = kn_value_;
                q.kt = kt_ratio_ * kn_value_;
                q.e = e_;
                q.mu = mu_;
                for (const auto& o : overrides_) {
                    const int sa = ctx.species_id(o.species[0]), sb = ctx.species_id(o.species[1]);
                    if (sa < 0 || sb < 0)
                        throw ConfigError(fmt::format("unknown species in pairs: [{}, {}] in {}",
                                                      o.species[0], o.species[1], o.where));
                    if ((sa == static_cast<int>(a) && sb == static_cast<int>(b)) ||
                        (sa == static_cast<int>(b) && sb == static_cast<int>(a))) {
                        if (o.e) q.e = *o.e;
                        if (o.mu) q.mu = *o.mu;
                    }
                }
                q.beta = restitution_beta(q.e);
                table_[a * ns + b] = q;
            }
        hist_ = tangential_ ? ctx.history_id("lsd_tangential_spring") : -1;
        // shortest collision time: lightest possible pair (two smallest particles), undamped
        Real mmin = kInf;
        for (std::size_t s = 0; s < ns; ++s)
            if (std::isfinite((*ctx.species_r_min)[s]))
                mmin = std::min(mmin, 4.0 / 3.0 * std::numbers::pi * (*ctx.species)[s].density *
                                          std::pow((*ctx.species_r_min)[s], 3));
        tc_min_ = std::isfinite(mmin) ? std::numbers::pi * std::sqrt(0.5 * mmin / kn_value_) : kInf;
        m_light_ = 0.5 * mmin;
        r_min_ = kInf;
        for (Real r : *ctx.species_r_min) r_min_ = std::min(r_min_, r);
    }

    TimeScales time_scales(Real v_ref) const override {
        TimeScales t;
        t.collision = tc_min_; // independent of the impact speed
        // peak overlap of the lightest pair at v_ref: v sqrt(m*/kn), relative to R* = r_min / 2
        t.overlap_ratio = v_ref * std::sqrt(m_light_ / kn_value_) / (0.5 * r_min_);
        return t;
    }

    std::string report() const override {
        return fmt::format("  linear_spring_dashpot: kn = {:.6g} N/m, kt = {:.6g} N/m, e = {}, "
                           "mu_s = {}, tangential {}, shortest collision {:.4g} s",
                           kn_value_, kt_ratio_ * kn_value_, e_, mu_, tangential_ ? "on" : "off",
                           tc_min_);
    }

    void compute(ContactBatch& b) const override {
        if (tangential_) {
            if (rotation_mode_ == "project_rescale")
                run<true, true>(b);
            else
                run<true, false>(b);
        } else {
            run<false, false>(b);
        }
    }

    Real potential_energy(const ContactBatch& b) const override {
        ExactSum e; // exact: independent of the order of the contacts
        const Vec3* xi = tangential_ ? reinterpret_cast<const Vec3*>(b.history[hist_]) : nullptr;
        for (std::size_t k = 0; k < b.n; ++k) {
            const PairParams& q = table_[static_cast<std::size_t>(b.pair[k])];
            e.add(0.5 * q.kn * b.overlap[k] * b.overlap[k]);
            if (xi) e.add(0.5 * q.kt * xi[b.row[k]].squaredNorm());
        }
        return e.value();
    }

private:
    template <bool Tangential, bool Rescale>
    void run(ContactBatch& b) const {
        Vec3* xi = Tangential ? reinterpret_cast<Vec3*>(b.history[hist_]) : nullptr;
        const Real dt = b.dt;
        const bool tdamp = tdamp_;
        const Real rt = kt_ratio_;
        for_each_contact(b, [&](std::size_t k) {
            const PairParams& q = table_[static_cast<std::size_t>(b.pair[k])];
            const Real gn = -2.0 * q.beta * std::sqrt(q.kn * b.mstar[k]);
            const Real fn = q.kn * b.overlap[k] - gn * b.vn[k];
            b.fn[k] += fn;
            if constexpr (Tangential) {
                Vec3& s = xi[b.row[k]];
                const Vec3& n = b.normal[k];
                const Vec3& vt = b.vt[k];
                // 1. into the current tangent plane
                const Real len = s.norm();
                s -= s.dot(n) * n;
                if constexpr (Rescale) {
                    const Real nl = s.norm();
                    if (nl > 1e-12 && len > 0) s *= len / nl;
                }
                // 2. increment, 3. trial force
                s += vt * dt;
                const Real gt = tdamp ? rt * gn : 0.0;
                Vec3 f0 = -q.kt * s - gt * vt;
                // 4. Coulomb cap (test on the total force), spring reset while sliding
                const Real cap = q.mu * std::fabs(fn);
                const Real f0n = f0.norm();
                if (q.kt <= 0 || cap <= 0) {
                    s.setZero();
                    f0.setZero();
                } else if (f0n > cap) {
                    f0 *= cap / f0n;
                    s = -(f0 + gt * vt) / q.kt;
                }
                b.ft[k] += f0;
            }
        });
    }

    struct Override {
        std::vector<std::string> species;
        std::optional<Real> e, mu;
        std::string where;
    };
    std::optional<Real> kn_, tc_ref_;
    Real ref_radius_ = 0, e_ = 0.5, mu_ = 0.5, kt_ratio_ = 2.0 / 7.0;
    bool tdamp_ = true, tangential_ = true;
    std::string rotation_mode_;
    std::vector<Override> overrides_;
    std::vector<PairParams> table_;
    Real kn_value_ = 0, tc_min_ = kInf, m_light_ = 0, r_min_ = 1;
    int hist_ = -1;
    int ns_ = 0;
};

} // namespace

GMIX_PLUGIN("linear_spring_dashpot", "0.1.0",
            GMIX_CONTACT(LinearSpringDashpot, "linear_spring_dashpot",
                         "linear spring-dashpot normal force with restitution damping, linear "
                         "tangential spring with Coulomb cap"))
