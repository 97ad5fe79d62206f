// velocity_verlet: kick-drift-kick (physics.md section 8); rotation only if the store has it.
#include <gmix/plugin/plugin.hpp>

namespace {
using namespace gmix;

class VelocityVerlet final : public Integrator {
public:
    explicit VelocityVerlet(Params&) {}
    void pre(ParticleStore& P, Real dt) override {
        const std::size_t n = P.size();
        const Real h = 0.5 * dt;
        for (std::size_t a = 0; a < n; ++a) {
            P.v[a] += h * P.inv_mass[a] * P.f[a];
            P.x[a] += dt * P.v[a];
        }
        if (P.has_rotation())
            for (std::size_t a = 0; a < n; ++a) P.omega[a] += h * P.inv_inertia[a] * P.torque[a];
    }
    void post(ParticleStore& P, Real dt) override {
        const std::size_t n = P.size();
        const Real h = 0.5 * dt;
        for (std::size_t a = 0; a < n; ++a) P.v[a] += h * P.inv_mass[a] * P.f[a];
        if (P.has_rotation())
            for (std::size_t a = 0; a < n; ++a) P.omega[a] += h * P.inv_inertia[a] * P.torque[a];
    }
};
} // namespace

GMIX_PLUGIN("velocity_verlet", "0.1.0",
            GMIX_INTEGRATOR(VelocityVerlet, "velocity_verlet",
                            "velocity Verlet (kick-drift-kick), translation and rotation"))
