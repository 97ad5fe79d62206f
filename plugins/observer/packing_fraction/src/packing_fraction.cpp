// packing_fraction: the settled solid fraction in the core of a bed poured into a vertical
// cylinder (the density calibration, method 'core', docs/hsbr.md), and the
// particle density rho_p = rho_b / phi that reproduces a target bulk density.
#include <gmix/core/exact_sum.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace {
using namespace gmix;

class PackingFraction final : public CheckpointFields<PackingFraction> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit PackingFraction(Params& p) : sched_(parse_schedule(p, 1000)) {
        radius_ = p.get<Real>("cylinder_radius", gt(0),
                              "inner radius of the vertical cylinder about the z axis (m)");
        floor_ = p.get<Real>("floor", 0.0, any(), "z of the floor (m)");
        margin_ = p.get<Real>("margin", 0.0, ge(0),
                              "core margin from walls, floor and free surface (m); 0: 3 d_max");
        rho_b_ = p.get<Real>("bulk_density", 368.0, gt(0), "target bulk density (kg/m^3)");
        v_settled_ = p.get<Real>("settled_speed", 1e-3, gt(0),
                                 "the bed counts as settled below this max speed (m/s)");
    }
    Schedule schedule() const override { return sched_; }
    void sample(const SceneView& s, const StepInfo& info) override {
        const ParticleStore& P = s.particles();
        if (P.size() == 0) return;
        // exact sums: independent of the storage order of the particles
        Real dmax = 0, vmax = 0;
        ExactSum srho, svs;
        for (std::size_t a = 0; a < P.size(); ++a) {
            dmax = std::max(dmax, 2 * P.radius[a]);
            vmax = std::max(vmax, P.v[a].norm());
            srho.add(P.mass[a] / (4.0 / 3.0 * std::numbers::pi * std::pow(P.radius[a], 3)));
        }
        const Real rho = srho.value() / static_cast<Real>(P.size());
        const Real m = margin_ > 0 ? margin_ : 3 * dmax;
        // free surface: the height below which 99 % of the particle centres lie
        std::vector<Real> z;
        for (const auto& x : P.x) z.push_back(x.z());
        std::sort(z.begin(), z.end());
        const Real top = z[static_cast<std::size_t>(0.99 * static_cast<Real>(z.size() - 1))];
        const Real z0 = floor_ + m, z1 = top - m, rc = radius_ - m;
        if (z1 > z0 && rc > 0)
            for (std::size_t a = 0; a < P.size(); ++a) {
                const Vec3& x = P.x[a];
                if (x.z() >= z0 && x.z() <= z1 && std::hypot(x.x(), x.y()) <= rc)
                    svs.add(4.0 / 3.0 * std::numbers::pi * std::pow(P.radius[a], 3));
            }
        const Real vs = svs.value();
        const Real vc = (z1 > z0 && rc > 0) ? std::numbers::pi * rc * rc * (z1 - z0) : NAN;
        t_.push_back(info.t);
        phi_.push_back(vc > 0 ? vs / vc : NAN);
        vmax_.push_back(vmax);
        top_.push_back(top);
        core_.push_back(vc);
        rho_used_ = rho;
        margin_used_ = m;
    }
    void finish(ResultSink& out) override {
        out.write_table("", {"t", "phi_core", "max_speed", "surface", "core_volume"},
                        {t_, phi_, vmax_, top_, core_});
        const Real phi = phi_.empty() ? NAN : phi_.back();
        out.attr("", "phi", phi);
        out.attr("", "rho_p_for_bulk_density", rho_b_ / phi);
        out.attr("", "bulk_density_target", rho_b_);
        out.attr("", "rho_p_used", rho_used_);
        out.attr("", "settled",
                 std::string(!vmax_.empty() && vmax_.back() < v_settled_ ? "yes" : "no"));
        out.attr("", "final_max_speed", vmax_.empty() ? NAN : vmax_.back());
        out.attr("", "margin", margin_used_);
        out.attr("", "units",
                 std::string("t: s, phi_core: -, max_speed: m/s, surface: m, core_volume: m^3"));
        fmt::print("packing_fraction: phi = {:.4f} in a core of {:.4g} m^3 (margin {:.4g} m), "
                   "final max speed {:.3g} m/s "
                   "({}settled); rho_p = rho_b / phi = {} / {:.4f} = {:.1f} kg/m^3\n",
                   phi, core_.empty() ? NAN : core_.back(), margin_used_,
                   vmax_.empty() ? NAN : vmax_.back(),
                   !vmax_.empty() && vmax_.back() < v_settled_ ? "" : "NOT ", rho_b_, phi,
                   rho_b_ / phi);
    }

    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("t", s.t_);
        io("phi", s.phi_);
        io("vmax", s.vmax_);
        io("top", s.top_);
        io("core", s.core_);
        io("rho_used", s.rho_used_);
        io("margin_used", s.margin_used_);
    }

private:
    Schedule sched_;
    Real radius_ = 0, floor_ = 0, margin_ = 0, rho_b_ = 368, v_settled_ = 1e-3, rho_used_ = NAN,
         margin_used_ = NAN;
    std::vector<Real> t_, phi_, vmax_, top_, core_;
};
} // namespace

GMIX_PLUGIN(
    "packing_fraction", "0.1.0",
    GMIX_OBSERVER(PackingFraction, "packing_fraction",
                  "settled core solid fraction in a vertical cylinder (density calibration)"))
