// The Hertz-Mindlin-rolling family as three laws, and the four contact models made of them:
//   hertz                  Hertz normal force with restitution damping (normal, damping slots);
//                          publishes the per-pair tables Gstar and restitution_beta
//   mindlin                Mindlin tangential spring with history and a Coulomb cap (tangential)
//   rolling                Luding rolling resistance, spring-dashpot-slider (rolling)
//   hertz_mindlin_rolling  the three fused into one pass over the batch (one key block)
// The fused model is the same laws composed at compile time, so it equals hertz + mindlin +
// rolling composed as slot models bit for bit.
#include "hertz_family.hpp"

namespace {
using namespace gmix;

struct HertzLaw {
    static constexpr unsigned slots = slot_normal | slot_damping;
    static constexpr bool needs_root = true;
    static std::vector<PairKey> pair_keys() { return {hm::kRestitutionKey}; }

    HertzLaw(Params& p, const LawSetup& s) : cfg(hm::parse_hertz(p, false)), setup(s) {}
    void declare(Requirements& r) const {
        r.provide_pair_table("Gstar");
        r.provide_pair_table("restitution_beta");
    }
    void bind(const BindContext& ctx) {
        cfg.pairs = *setup.pairs;
        b = hm::bind_hertz(cfg, ctx);
        ctx.publish_pair_table("Gstar", b.Gstar);
        ctx.publish_pair_table("restitution_beta", b.beta);
        rmin = *ctx.species_r_min;
        species = ctx.species;
        walls = *ctx.geometry_species;
        tables = ctx.pair_tables;
    }
    void force(ContactBatch& t, const Contact& c) const {
        t.fn[c.k] += hm::hertz_normal_root(b.Estar[c.pair], b.beta[c.pair], cfg.clamp,
                                           t.overlap[c.k], c.root, t.mstar[c.k], t.vn[c.k]);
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
    std::vector<Real> rmin;
    const std::vector<Species>* species = nullptr;
    std::vector<int> walls;
    const std::map<std::string, std::vector<Real>>* tables = nullptr;
};

struct MindlinLaw {
    static constexpr unsigned slots = slot_tangential;
    static constexpr bool needs_root = true;
    static constexpr const char* no_time_scales =
        "mindlin: the tangential spring enters the normal law's coupled-mode check";
    static std::vector<PairKey> pair_keys() { return {hm::kMuKey}; }

    MindlinLaw(Params& p, const LawSetup& s) : cfg(hm::parse_mindlin(p, false)), setup(s) {}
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
        mu = pair_table(ctx, cfg.mu, *setup.pairs, "mu_s");
        hist = ctx.history_id("mindlin_spring");
        ctx.publish_pair_table("tangential_stiffness_factor",
                               std::vector<Real>(ctx.n_species() * ctx.n_species(), cfg.ct));
    }
    void force(ContactBatch& t, const Contact& c) const {
        Vec3* xi = reinterpret_cast<Vec3*>(t.history[hist]);
        const std::size_t k = c.k, q = c.pair;
        t.ft[k] += hm::mindlin_force(cfg, mu[q], gstar[q], beta[q], xi[t.row[k]], t.normal[k],
                                     t.vt[k], c.root, t.mstar[k], t.fn[k], t.dt);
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
    std::vector<Real> gstar, beta, mu;
    int hist = -1;
};

struct RollingLaw {
    static constexpr unsigned slots = slot_rolling;
    static constexpr bool needs_root = true;
    static constexpr const char* no_time_scales =
        "rolling: the rolling spring enters the normal law's coupled-mode check";
    static std::vector<PairKey> pair_keys() { return {hm::kMuRKey}; }

    // fused: the keys share a block with mindlin's, so the Coulomb test is rolling_coulomb_test
    RollingLaw(Params& p, const LawSetup& s)
        : cfg(hm::parse_rolling(p, false, s.fused)), setup(s) {}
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
        mu_r = pair_table(ctx, cfg.mu_r, *setup.pairs, "mu_r");
        hist = ctx.history_id("rolling_spring");
        const std::size_t n2 = ctx.n_species() * ctx.n_species();
        ctx.publish_pair_table("rolling_stiffness_factor", std::vector<Real>(n2, 1.0));
        ctx.publish_pair_table("rolling_lever_factor",
                               std::vector<Real>(n2, cfg.two_rstar ? 2.0 : 1.0));
    }
    void force(ContactBatch& t, const Contact& c) const {
        Vec3* xr = reinterpret_cast<Vec3*>(t.history[hist]);
        const std::size_t k = c.k, q = c.pair;
        t.tr[k] += hm::rolling_torque(cfg, mu_r[q], gstar[q], beta[q], xr[t.row[k]], t.normal[k],
                                      t.wrel[k], t.rstar[k], c.root, t.mstar[k], t.fn[k], t.dt);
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
    std::vector<Real> gstar, beta, mu_r;
    int hist = -1;
};

} // namespace

GMIX_PLUGIN(
    "hertz_mindlin", "0.2.0",
    GMIX_LAWS("hertz", "Hertz normal force with restitution-based damping (frictionless alone)",
              HertzLaw),
    GMIX_LAWS("mindlin", "Mindlin tangential spring with history and Coulomb sliding", MindlinLaw),
    GMIX_LAWS("rolling", "Luding rolling resistance (spring-dashpot-slider)", RollingLaw),
    GMIX_LAWS("hertz_mindlin_rolling", "fused Hertz + Mindlin + rolling resistance in one pass",
              HertzLaw, MindlinLaw, RollingLaw))
