// The Hertz-Mindlin-rolling family as three laws, and the four contact models made of them:
//   hertz                  Hertz normal force with restitution damping (normal, damping slots);
//                          publishes the per-pair tables Gstar and restitution_beta
//   mindlin                Mindlin tangential spring with history and a Coulomb cap (tangential)
//   rolling                Luding rolling resistance, spring-dashpot-slider (rolling)
//   hertz_mindlin_rolling  the three fused into one pass over the batch (one key block)
// The fused model is the same laws composed at compile time, so it equals hertz + mindlin +
// rolling composed as slot models bit for bit.
#include "hertz_family.hpp"
#include "hm_fused.hpp"

namespace {
using namespace gmix;

struct HertzLaw {
    static constexpr const char* name = "hertz";
    static constexpr unsigned slots = slot_normal | slot_damping;
    static constexpr bool needs_root = true;
    static std::vector<PairKey> pair_keys() { return {hm::kRestitution.pair()}; }

    HertzLaw(Params& p, const LawSetup& s) : cfg(hm::parse_hertz(p)), setup(s) {}
    void declare(Requirements& r) const {
        r.provide_pair_table("Gstar");
        r.provide_pair_table("restitution_beta");
    }
    void bind(const BindContext& ctx) {
        cfg.pairs = *setup.pairs;
        b = hm::bind_hertz(cfg, ctx);
        damp_n.resize(b.beta.size());
        for (std::size_t q = 0; q < b.beta.size(); ++q)
            damp_n[q] = hm::damp_factor(b.beta[q], 2 * b.Estar[q]);
        ctx.publish_pair_table("Gstar", b.Gstar);
        ctx.publish_pair_table("restitution_beta", b.beta);
        rmin = *ctx.species_r_min;
        species = ctx.species;
        walls = *ctx.geometry_species;
        tables = ctx.pair_tables;
    }
    void force(ContactBatch& t, const Contact& c) const {
        t.fn[c.k] +=
            hm::lane::hertz_normal(lanes::Lane1{}, cfg.clamp, b.Estar[c.pair], damp_n[c.pair],
                                   t.overlap[c.k], c.root, c.rootm, t.vn[c.k]);
    }
    Real energy(const ContactBatch& t, const Contact& c) const {
        return hm::hertz_energy(b.Estar[c.pair], t.overlap[c.k], t.rstar[c.k]);
    }
    TimeScales time_scales(Real v) const {
        // the tangential and rolling springs of the composed laws (published at their bind,
        // which follows this one), for the coupled-mode check
        auto table = [&](const char* name) {
            const auto it = tables->find(name);
            return it == tables->end() ? std::vector<Real>{} : it->second;
        };
        const std::vector<Real> lever = table("rolling_lever_factor");
        return b.scales(rmin, *species, cfg.mode, walls, v, table("tangential_stiffness_factor"),
                        table("rolling_stiffness_factor"),
                        lever.empty() ? 1 : lever.front() * lever.front());
    }
    std::string report() const { return hm::hertz_report(cfg, b); }

    hm::HertzConfig cfg;
    LawSetup setup;
    hm::HertzBound b;
    std::vector<Real> damp_n; // per pair: the normal dashpot's factor on sqrt(s m*)
    std::vector<Real> rmin;
    const std::vector<Species>* species = nullptr;
    std::vector<int> walls;
    const std::map<std::string, std::vector<Real>>* tables = nullptr;
};

struct MindlinLaw {
    static constexpr const char* name = "mindlin";
    static constexpr unsigned slots = slot_tangential;
    static constexpr bool needs_root = true;
    static constexpr const char* no_time_scales =
        "mindlin: the tangential spring enters the normal law's coupled-mode check";
    static std::vector<PairKey> pair_keys() { return {hm::kMuS.pair()}; }

    MindlinLaw(Params& p, const LawSetup& s) : cfg(hm::parse_mindlin(p)), setup(s) {}
    void declare(Requirements& r) const {
        r.need_rotation();
        r.add_history("mindlin_spring", 3);
        r.need_pair_table("Gstar");
        r.need_pair_table("restitution_beta");
        r.provide_pair_table("tangential_stiffness_factor");
    }
    void bind(const BindContext& ctx) {
        gstar = ctx.pair_table("Gstar");
        beta = ctx.pair_table("restitution_beta");
        mu = pair_table(ctx, cfg.mu, *setup.pairs, hm::kMuS);
        damp_t.resize(gstar.size());
        for (std::size_t q = 0; q < gstar.size(); ++q)
            damp_t[q] = hm::damp_factor(beta[q], 8 * gstar[q]);
        hist = ctx.history_id("mindlin_spring");
        ctx.publish_pair_table("tangential_stiffness_factor",
                               std::vector<Real>(ctx.n_species() * ctx.n_species(), cfg.ct));
    }
    void force(ContactBatch& t, const Contact& c) const {
        Vec3& xi = reinterpret_cast<Vec3*>(t.history[hist])[t.row[c.k]];
        const std::size_t k = c.k, q = c.pair;
        lanes::V3<Real> x = lanes::v3(xi);
        const lanes::V3<Real> f =
            hm::lane::mindlin(lanes::Lane1{}, cfg.total_test, cfg.damping, cfg.rescale, cfg.ct,
                              mu[q], gstar[q], damp_t[q], x, lanes::v3(t.normal[k]),
                              lanes::v3(t.vt[k]), c.root, c.rootm, t.fn[k], t.dt);
        xi = lanes::vec3(x);
        t.ft[k] += lanes::vec3(f);
    }
    Real energy(const ContactBatch& t, const Contact& c) const {
        const Vec3* xi = reinterpret_cast<const Vec3*>(t.history[hist]);
        const Real kt = cfg.ct * 8 * gstar[c.pair] * c.root;
        return 0.5 * kt * xi[t.row[c.k]].squaredNorm();
    }
    std::string report() const {
        return fmt::format("  mindlin: mu_s = {}, c_t = {}, damping {}, coulomb_test {}, {}",
                           cfg.mu, cfg.ct, cfg.damping ? "on" : "off",
                           cfg.total_test ? "total" : "spring",
                           cfg.rescale ? "project_rescale" : "project");
    }

    hm::MindlinConfig cfg;
    LawSetup setup;
    std::vector<Real> gstar, beta, mu, damp_t;
    int hist = -1;
};

struct RollingLaw {
    static constexpr const char* name = "rolling";
    static constexpr unsigned slots = slot_rolling;
    static constexpr bool needs_root = true;
    static constexpr const char* no_time_scales =
        "rolling: the rolling spring enters the normal law's coupled-mode check";
    static std::vector<PairKey> pair_keys() { return {hm::kMuR.pair()}; }

    // fused: the keys share a block with mindlin's, so the Coulomb test is rolling_coulomb_test
    RollingLaw(Params& p, const LawSetup& s) : cfg(hm::parse_rolling(p, s.fused)), setup(s) {}
    void declare(Requirements& r) const {
        r.need_rotation();
        r.add_history("rolling_spring", 3);
        r.need_pair_table("Gstar");
        r.need_pair_table("restitution_beta");
        r.provide_pair_table("rolling_stiffness_factor");
        r.provide_pair_table("rolling_lever_factor");
    }
    void bind(const BindContext& ctx) {
        gstar = ctx.pair_table("Gstar");
        beta = ctx.pair_table("restitution_beta");
        mu_r = pair_table(ctx, cfg.mu_r, *setup.pairs, hm::kMuR);
        damp_r.resize(gstar.size());
        for (std::size_t q = 0; q < gstar.size(); ++q)
            damp_r[q] = cfg.fr * hm::damp_factor(beta[q], 8 * gstar[q]);
        hist = ctx.history_id("rolling_spring");
        const std::size_t n2 = ctx.n_species() * ctx.n_species();
        ctx.publish_pair_table("rolling_stiffness_factor", std::vector<Real>(n2, 1.0));
        ctx.publish_pair_table("rolling_lever_factor",
                               std::vector<Real>(n2, cfg.two_rstar ? 2.0 : 1.0));
    }
    void force(ContactBatch& t, const Contact& c) const {
        Vec3& xr = reinterpret_cast<Vec3*>(t.history[hist])[t.row[c.k]];
        const std::size_t k = c.k, q = c.pair;
        lanes::V3<Real> x = lanes::v3(xr);
        const lanes::V3<Real> tq = hm::lane::rolling(
            lanes::Lane1{}, cfg.total_test, cfg.two_rstar ? 2 * t.rstar[k] : t.rstar[k], mu_r[q],
            gstar[q], damp_r[q], x, lanes::v3(t.normal[k]), lanes::v3(t.wrel[k]), c.root, c.rootm,
            t.fn[k], t.dt);
        xr = lanes::vec3(x);
        t.tr[k] += lanes::vec3(tq);
    }
    Real energy(const ContactBatch& t, const Contact& c) const {
        const Vec3* xr = reinterpret_cast<const Vec3*>(t.history[hist]);
        return 0.5 * 8 * gstar[c.pair] * c.root * xr[t.row[c.k]].squaredNorm();
    }
    std::string report() const {
        return fmt::format("  rolling: mu_r = {}, lever {}, damping factor {}, {} {}", cfg.mu_r,
                           cfg.two_rstar ? "2 R*" : "R*", cfg.fr,
                           setup.fused ? "rolling_coulomb_test" : "coulomb_test",
                           cfg.total_test ? "total" : "spring");
    }

    hm::RollingConfig cfg;
    LawSetup setup;
    std::vector<Real> gstar, beta, mu_r, damp_r;
    int hist = -1;
};

/// The three laws fused, with the fused particle-pair pass: kinematics, laws and each contact's
/// force and torques in one pass over vector lanes, on the best instruction set of the machine
/// (or the one given by simd:), bitwise the batch path.
class HertzMindlinRolling final : public LawModel<HertzLaw, MindlinLaw, RollingLaw> {
public:
    explicit HertzMindlinRolling(Params& p) : LawModel(p) {
        const std::string want = p.choice(
            "simd", "auto", {"auto", "avx3", "avx2", "sse4", "emu128", "scalar"},
            "instruction set of the fused particle-pair pass: auto (the best this machine has), "
            "or one of them (every one gives the same bits)");
        const auto all = hm::fused_targets();
        for (const hm::FusedTarget& t : all)
            if (want == "auto" || t.name == want) {
                target_ = t;
                break;
            }
        if (!target_.run && !p.describing()) {
            std::string have;
            for (const auto& t : all) have += (have.empty() ? "" : ", ") + t.name;
            p.fail_key("simd", "this machine does not run '" + want + "' (it runs: " + have +
                                   "); give auto");
        }
    }
    void bind(const BindContext& ctx) override {
        LawModel::bind(ctx);
        const auto& [h, m, r] = laws();
        const std::size_t np = h.b.Estar.size();
        fl_.table.assign(np * hm::FusedLaw::kFields, 0);
        for (std::size_t q = 0; q < np; ++q) {
            Real* row = fl_.table.data() + q * hm::FusedLaw::kFields;
            row[hm::FusedLaw::Estar] = h.b.Estar[q];
            row[hm::FusedLaw::damp_n] = h.damp_n[q];
            row[hm::FusedLaw::Gstar] = m.gstar[q];
            row[hm::FusedLaw::damp_t] = m.damp_t[q];
            row[hm::FusedLaw::mu] = m.mu[q];
            row[hm::FusedLaw::mu_r] = r.mu_r[q];
            row[hm::FusedLaw::damp_r] = r.damp_r[q];
        }
        fl_.one_pair = np == 1;
        fl_.clamp = h.cfg.clamp;
        fl_.total_t = m.cfg.total_test;
        fl_.damping = m.cfg.damping;
        fl_.rescale = m.cfg.rescale;
        fl_.ct = m.cfg.ct;
        fl_.total_r = r.cfg.total_test;
        fl_.two_rstar = r.cfg.two_rstar;
        fl_.hist_t = m.hist;
        fl_.hist_r = r.hist;
    }
    bool fuses_pairs() const override { return target_.run != nullptr; }
    void compute_pairs(FusedPairs& f) const override { target_.run(fl_, f); }
    std::string pairs_target() const override { return target_.name; }
    std::string report() const override {
        std::string all;
        for (const auto& t : hm::fused_targets()) all += (all.empty() ? "" : ", ") + t.name;
        return LawModel::report() + "\n  fused particle-pair pass: simd " + target_.name +
               " (this machine runs " + all + ")";
    }

private:
    hm::FusedTarget target_;
    hm::FusedLaw fl_;
};

} // namespace

GMIX_PLUGIN("hertz_mindlin", "0.2.0",
            GMIX_LAWS("hertz",
                      "Hertz normal force with restitution-based damping (frictionless alone)",
                      HertzLaw),
            GMIX_LAWS("mindlin", "Mindlin tangential spring with history and Coulomb sliding",
                      MindlinLaw),
            GMIX_LAWS("rolling", "Luding rolling resistance (spring-dashpot-slider)", RollingLaw),
            GMIX_CONTACT(HertzMindlinRolling, "hertz_mindlin_rolling",
                         "fused Hertz + Mindlin + rolling resistance in one vectorised pass"))
