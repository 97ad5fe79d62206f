// energy: kinetic (translational, rotational), gravitational potential, elastic energy stored in
// contacts, total, and energy dissipated so far (initial total minus current total; exact for
// static walls, moving walls add their work).
#include <gmix/core/exact_sum.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

namespace {
using namespace gmix;

class Energy final : public CheckpointFields<Energy> {
public:
    explicit Energy(Params& p) : sched_(parse_schedule(p, 100)) {}
    void declare(Requirements& r) const override { r.contact_energy = true; }
    // over processes: sampled on the first one over every particle; the contact energy is the
    // exact sum the scene takes over the processes before
    Distribution distribution() const override { return Distribution::gathered; }
    Schedule schedule() const override { return sched_; }
    void sample(const SceneView& s, const StepInfo& info) override {
        const ParticleStore& P = s.particles();
        // exact sums: independent of the storage order of the particles
        ExactSum skt, skr, spot;
        const Vec3 g = s.gravity();
        for (std::size_t a = 0; a < P.size(); ++a) {
            skt.add(0.5 * P.mass[a] * P.v[a].squaredNorm());
            spot.add(-P.mass[a] * g.dot(P.x[a]));
        }
        if (P.has_rotation())
            for (std::size_t a = 0; a < P.size(); ++a)
                skr.add(0.5 * P.inertia[a] * P.omega[a].squaredNorm());
        const Real kt = skt.value(), kr = skr.value(), pot = spot.value();
        const Real el = s.contact_potential_energy();
        const Real tot = kt + kr + pot + el;
        if (t_.empty()) e0_ = tot;
        t_.push_back(info.t);
        col_[0].push_back(kt);
        col_[1].push_back(kr);
        col_[2].push_back(pot);
        col_[3].push_back(el);
        col_[4].push_back(tot);
        col_[5].push_back(e0_ - tot);
    }
    void finish(ResultSink& out) override {
        out.write_table("",
                        {"t", "kinetic_translational", "kinetic_rotational", "potential", "elastic",
                         "total", "dissipated"},
                        {t_, col_[0], col_[1], col_[2], col_[3], col_[4], col_[5]});
        out.attr("", "units", std::string("t: s, energies: J"));
    }

    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("t", s.t_);
        for (std::size_t k = 0; k < s.col_.size(); ++k) io("col" + std::to_string(k), s.col_[k]);
        io("e0", s.e0_);
    }

private:
    Schedule sched_;
    std::vector<Real> t_;
    std::array<std::vector<Real>, 6> col_;
    Real e0_ = 0;
};
} // namespace

GMIX_PLUGIN("energy", "0.1.0",
            GMIX_OBSERVER(Energy, "energy",
                          "kinetic, potential, elastic and dissipated energy time series"))
