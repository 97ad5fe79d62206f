// hertz_mindlin_rolling: the three slot laws fused into one pass over the batch, computing
// sqrt(R* delta) once. Same configuration keys as hertz + mindlin + rolling in one block, same
// history columns; a test checks it equals the composed version to round-off.
#include "hertz_family.hpp"

namespace {
using namespace gmix;

class HertzMindlinRolling final : public ContactModel {
public:
    explicit HertzMindlinRolling(Params& p)
        : h_(hm::parse_hertz(p, false)), t_(hm::parse_mindlin(p, false)),
          r_(hm::parse_rolling(p, false, true)),
          pairs_(hm::parse_pairs(p, {hm::kRestitutionKey, hm::kMuKey, hm::kMuRKey})) {
        h_.pairs = pairs_;
    }
    unsigned slots() const override {
        return slot_normal | slot_damping | slot_tangential | slot_rolling;
    }
    void declare(Requirements& r) const override {
        r.need_rotation();
        r.add_history("mindlin_spring", 3);
        r.add_history("rolling_spring", 3);
    }
    void bind(const BindContext& ctx) override {
        b_ = hm::bind_hertz(h_, ctx);
        mu_ = hm::pair_table(ctx, t_.mu, pairs_, "mu_s");
        mu_r_ = hm::pair_table(ctx, r_.mu_r, pairs_, "mu_r");
        ht_ = ctx.history_id("mindlin_spring");
        hr_ = ctx.history_id("rolling_spring");
        rmin_ = *ctx.species_r_min;
        species_ = ctx.species;
        walls_ = *ctx.geometry_species;
    }
    TimeScales time_scales(Real v) const override {
        const std::size_t n2 = b_.Estar.size();
        const Real lever = r_.two_rstar ? 2 : 1;
        return b_.scales(rmin_, *species_, h_.mode, walls_, v, std::vector<Real>(n2, t_.ct),
                         std::vector<Real>(n2, 1.0), lever * lever);
    }
    std::string report() const override {
        return hm::hertz_report(h_, b_) +
               fmt::format(
                   "\n  mindlin (fused): mu_s = {}, c_t = {}, coulomb_test {}; rolling (fused): "
                   "mu_r = {}, lever {}, rolling_coulomb_test {}",
                   t_.mu, t_.ct, t_.total_test ? "total" : "spring", r_.mu_r,
                   r_.two_rstar ? "2 R*" : "R*", r_.total_test ? "total" : "spring");
    }
    void compute(ContactBatch& b) override {
        Vec3* xi = reinterpret_cast<Vec3*>(b.history[ht_]);
        Vec3* xr = reinterpret_cast<Vec3*>(b.history[hr_]);
        const bool clamp = h_.clamp;
        for_each_contact(b, [&](std::size_t k) {
            const std::size_t q = static_cast<std::size_t>(b.pair[k]);
            Real s;
            const Real fn = hm::hertz_normal(b_.Estar[q], b_.beta[q], clamp, b.overlap[k],
                                             b.rstar[k], b.mstar[k], b.vn[k], s);
            b.fn[k] += fn;
            b.ft[k] += hm::mindlin_force(t_, mu_[q], b_.Gstar[q], b_.beta[q], xi[b.row[k]],
                                         b.normal[k], b.vt[k], s, b.mstar[k], b.fn[k], b.dt);
            b.tr[k] +=
                hm::rolling_torque(r_, mu_r_[q], b_.Gstar[q], b_.beta[q], xr[b.row[k]], b.normal[k],
                                   b.wrel[k], b.rstar[k], s, b.mstar[k], b.fn[k], b.dt);
        });
    }
    Real potential_energy(const ContactBatch& b) const override {
        const Vec3* xi = reinterpret_cast<const Vec3*>(b.history[ht_]);
        const Vec3* xr = reinterpret_cast<const Vec3*>(b.history[hr_]);
        Real e = 0;
        for (std::size_t k = 0; k < b.n; ++k) {
            const std::size_t q = static_cast<std::size_t>(b.pair[k]);
            const Real st = 8 * b_.Gstar[q] * std::sqrt(b.rstar[k] * b.overlap[k]);
            e += hm::hertz_energy(b_.Estar[q], b.overlap[k], b.rstar[k]) +
                 0.5 * t_.ct * st * xi[b.row[k]].squaredNorm() +
                 0.5 * st * xr[b.row[k]].squaredNorm();
        }
        return e;
    }

private:
    hm::HertzConfig h_;
    hm::MindlinConfig t_;
    hm::RollingConfig r_;
    std::vector<hm::PairOverride> pairs_;
    hm::HertzBound b_;
    std::vector<Real> mu_, mu_r_;
    int ht_ = -1, hr_ = -1;
    std::vector<Real> rmin_;
    const std::vector<Species>* species_ = nullptr;
    std::vector<int> walls_;
};
} // namespace

GMIX_PLUGIN("hertz_mindlin_rolling", "0.1.0",
            GMIX_CONTACT(HertzMindlinRolling, "hertz_mindlin_rolling",
                         gmix::slot_normal | gmix::slot_damping | gmix::slot_tangential |
                             gmix::slot_rolling,
                         "fused Hertz + Mindlin + rolling resistance in one pass"))
