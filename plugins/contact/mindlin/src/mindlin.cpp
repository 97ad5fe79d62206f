// mindlin: Mindlin no-slip tangential spring with history, projection into the current tangent
// plane, tangential damping and a Coulomb cap (spring test by default). Needs the Gstar and
// restitution_beta tables of a normal model (hertz); publishes its stiffness factor for the
// time-step check of the coupled tangential/rotation mode.
#include "hertz_family.hpp"

namespace {
using namespace gmix;

class Mindlin final : public ContactModel {
public:
    explicit Mindlin(Params& p) : cfg_(hm::parse_mindlin(p)) {}
    unsigned slots() const override { return slot_tangential; }
    void declare(Requirements& r) const override {
        r.need_rotation();
        r.add_history("mindlin_spring", 3);
        r.need_pair_table("Gstar");
        r.need_pair_table("restitution_beta");
        r.provide_pair_table("tangential_stiffness_factor");
    }
    void bind(const BindContext& ctx) override {
        gstar_ = ctx.pair_table("Gstar");
        beta_ = ctx.pair_table("restitution_beta");
        mu_ = hm::pair_table(ctx, cfg_.mu, cfg_.pairs, "mu_s");
        hist_ = ctx.history_id("mindlin_spring");
        ctx.publish_pair_table("tangential_stiffness_factor",
                               std::vector<Real>(ctx.n_species() * ctx.n_species(), cfg_.ct));
    }
    std::string report() const override {
        return fmt::format("  mindlin: mu_s = {}, c_t = {}, damping {}, coulomb_test {}, {}",
                           cfg_.mu, cfg_.ct, cfg_.damping ? "on" : "off",
                           cfg_.total_test ? "total" : "spring",
                           cfg_.rescale ? "project_rescale" : "project");
    }
    void compute(ContactBatch& b) override {
        Vec3* xi = reinterpret_cast<Vec3*>(b.history[hist_]);
        for_each_contact(b, [&](std::size_t k) {
            const std::size_t q = static_cast<std::size_t>(b.pair[k]);
            const Real s = std::sqrt(b.rstar[k] * b.overlap[k]);
            b.ft[k] += hm::mindlin_force(cfg_, mu_[q], gstar_[q], beta_[q], xi[b.row[k]],
                                         b.normal[k], b.vt[k], s, b.mstar[k], b.fn[k], b.dt);
        });
    }
    Real potential_energy(const ContactBatch& b) const override {
        const Vec3* xi = reinterpret_cast<const Vec3*>(b.history[hist_]);
        Real e = 0;
        for (std::size_t k = 0; k < b.n; ++k) {
            const std::size_t q = static_cast<std::size_t>(b.pair[k]);
            const Real kt = cfg_.ct * 8 * gstar_[q] * std::sqrt(b.rstar[k] * b.overlap[k]);
            e += 0.5 * kt * xi[b.row[k]].squaredNorm();
        }
        return e;
    }

private:
    hm::MindlinConfig cfg_;
    std::vector<Real> gstar_, beta_, mu_;
    int hist_ = -1;
};
} // namespace

GMIX_PLUGIN("mindlin", "0.1.0",
            GMIX_CONTACT(Mindlin, "mindlin", gmix::slot_tangential,
                         "Mindlin tangential spring with history and Coulomb sliding"))
