// rolling: Luding (2008) rolling resistance, spring-dashpot-slider on the objective rolling
// velocity, stiffness 8 G* sqrt(R* delta) (the Mindlin tangential stiffness with c_t = 1).
#include "hertz_family.hpp"

namespace {
using namespace gmix;

class Rolling final : public ContactModel {
public:
    explicit Rolling(Params& p) : cfg_(hm::parse_rolling(p)) {}
    unsigned slots() const override { return slot_rolling; }
    void declare(Requirements& r) const override {
        r.need_rotation();
        r.add_history("rolling_spring", 3);
        r.need_pair_table("Gstar");
        r.need_pair_table("restitution_beta");
        r.provide_pair_table("rolling_stiffness_factor");
        r.provide_pair_table("rolling_lever_factor");
    }
    void bind(const BindContext& ctx) override {
        gstar_ = ctx.pair_table("Gstar");
        beta_ = ctx.pair_table("restitution_beta");
        mu_r_ = hm::pair_table(ctx, cfg_.mu_r, cfg_.pairs, "mu_r");
        hist_ = ctx.history_id("rolling_spring");
        const std::size_t n2 = ctx.n_species() * ctx.n_species();
        ctx.publish_pair_table("rolling_stiffness_factor", std::vector<Real>(n2, 1.0));
        ctx.publish_pair_table("rolling_lever_factor",
                               std::vector<Real>(n2, cfg_.two_rstar ? 2.0 : 1.0));
    }
    std::string report() const override {
        return fmt::format("  rolling: mu_r = {}, lever {}, damping factor {}, coulomb_test {}",
                           cfg_.mu_r, cfg_.two_rstar ? "2 R*" : "R*", cfg_.fr,
                           cfg_.total_test ? "total" : "spring");
    }
    void compute(ContactBatch& b) override {
        Vec3* xr = reinterpret_cast<Vec3*>(b.history[hist_]);
        for_each_contact(b, [&](std::size_t k) {
            const std::size_t q = static_cast<std::size_t>(b.pair[k]);
            const Real s = std::sqrt(b.rstar[k] * b.overlap[k]);
            b.tr[k] +=
                hm::rolling_torque(cfg_, mu_r_[q], gstar_[q], beta_[q], xr[b.row[k]], b.normal[k],
                                   b.wrel[k], b.rstar[k], s, b.mstar[k], b.fn[k], b.dt);
        });
    }
    Real potential_energy(const ContactBatch& b) const override {
        const Vec3* xr = reinterpret_cast<const Vec3*>(b.history[hist_]);
        Real e = 0;
        for (std::size_t k = 0; k < b.n; ++k) {
            const std::size_t q = static_cast<std::size_t>(b.pair[k]);
            e += 0.5 * 8 * gstar_[q] * std::sqrt(b.rstar[k] * b.overlap[k]) *
                 xr[b.row[k]].squaredNorm();
        }
        return e;
    }

private:
    hm::RollingConfig cfg_;
    std::vector<Real> gstar_, beta_, mu_r_;
    int hist_ = -1;
};
} // namespace

GMIX_PLUGIN("rolling", "0.1.0",
            GMIX_CONTACT(Rolling, "rolling", gmix::slot_rolling,
                         "Luding rolling resistance (spring-dashpot-slider)"))
