// hertz: Hertz normal force with restitution damping. Fills the normal and damping slots;
// publishes the per-pair tables Gstar and restitution_beta for mindlin and rolling. Composed
// alone it is a frictionless model: no history, no angular columns.
#include "hertz_family.hpp"

namespace {
using namespace gmix;

class Hertz final : public ContactModel {
public:
    explicit Hertz(Params& p) : cfg_(hm::parse_hertz(p)) {}
    unsigned slots() const override { return slot_normal | slot_damping; }
    void declare(Requirements& r) const override {
        r.provide_pair_table("Gstar");
        r.provide_pair_table("restitution_beta");
    }
    void bind(const BindContext& ctx) override {
        b_ = hm::bind_hertz(cfg_, ctx);
        ctx.publish_pair_table("Gstar", b_.Gstar);
        ctx.publish_pair_table("restitution_beta", b_.beta);
        rmin_ = *ctx.species_r_min;
        species_ = ctx.species;
        walls_ = *ctx.geometry_species;
        tables_ = ctx.pair_tables;
    }
    TimeScales time_scales(Real v) const override {
        // the tangential and rolling springs of the composed models (published at their bind,
        // which follows this one), for the coupled-mode check
        auto table = [&](const char* name) {
            const auto it = tables_->find(name);
            return it == tables_->end() ? std::vector<Real>{} : it->second;
        };
        const std::vector<Real> lever = table("rolling_lever_factor");
        return b_.scales(rmin_, *species_, cfg_.mode, walls_, v,
                         table("tangential_stiffness_factor"), table("rolling_stiffness_factor"),
                         lever.empty() ? 1 : lever.front() * lever.front());
    }
    std::string report() const override { return hm::hertz_report(cfg_, b_); }
    void compute(ContactBatch& b) override {
        const bool clamp = cfg_.clamp;
        for_each_contact(b, [&](std::size_t k) {
            const std::size_t q = static_cast<std::size_t>(b.pair[k]);
            Real s;
            b.fn[k] += hm::hertz_normal(b_.Estar[q], b_.beta[q], clamp, b.overlap[k], b.rstar[k],
                                        b.mstar[k], b.vn[k], s);
        });
    }
    Real potential_energy(const ContactBatch& b) const override {
        Real e = 0;
        for (std::size_t k = 0; k < b.n; ++k)
            e += hm::hertz_energy(b_.Estar[static_cast<std::size_t>(b.pair[k])], b.overlap[k],
                                  b.rstar[k]);
        return e;
    }

private:
    hm::HertzConfig cfg_;
    hm::HertzBound b_;
    std::vector<Real> rmin_;
    const std::vector<Species>* species_ = nullptr;
    std::vector<int> walls_;
    const std::map<std::string, std::vector<Real>>* tables_ = nullptr;
};
} // namespace

GMIX_PLUGIN("hertz", "0.1.0",
            GMIX_CONTACT(Hertz, "hertz", gmix::slot_normal | gmix::slot_damping,
                         "Hertz normal force with restitution-based damping (frictionless alone)"))
