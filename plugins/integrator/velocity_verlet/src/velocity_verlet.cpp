// velocity_verlet: kick-drift-kick; rotation only if the store has it.
#include <gmix/plugin/plugin.hpp>

namespace {
using namespace gmix;

class VelocityVerlet final : public Integrator {
public:
    explicit VelocityVerlet(Params&) {}
    // per particle, so any thread count gives the same numbers (OpenMP above 4096 particles)
    void pre(ParticleStore& P, Real dt) override {
        const auto n = static_cast<std::ptrdiff_t>(P.size());
        const Real h = 0.5 * dt;
        const bool rot = P.has_rotation();
#pragma omp parallel for schedule(static) if (n > 4096)
        for (std::ptrdiff_t q = 0; q < n; ++q) {
            const auto a = static_cast<std::size_t>(q);
            P.v[a] += h * P.inv_mass[a] * P.f[a];
            P.x[a] += dt * P.v[a];
            if (rot) P.omega[a] += h * P.inv_inertia[a] * P.torque[a];
        }
    }
    void post(ParticleStore& P, Real dt) override {
        const auto n = static_cast<std::ptrdiff_t>(P.size());
        const Real h = 0.5 * dt;
        const bool rot = P.has_rotation();
#pragma omp parallel for schedule(static) if (n > 4096)
        for (std::ptrdiff_t q = 0; q < n; ++q) {
            const auto a = static_cast<std::size_t>(q);
            P.v[a] += h * P.inv_mass[a] * P.f[a];
            if (rot) P.omega[a] += h * P.inv_inertia[a] * P.torque[a];
        }
    }
};
} // namespace

GMIX_PLUGIN("velocity_verlet", "0.1.0",
            GMIX_INTEGRATOR(VelocityVerlet, "velocity_verlet",
                            "velocity Verlet (kick-drift-kick), translation and rotation"))
