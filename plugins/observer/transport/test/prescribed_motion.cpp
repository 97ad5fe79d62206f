// Test-only integrator: every particle turns rigidly about the z axis with period T and walks
// along z (Brownian, diffusion coefficient D, reflected at 0 and L). Forces are ignored. It gives
// the transport observers a scene with known answers: cycle time T, mean angular velocity 2 pi/T,
// and axial dispersion of bounded diffusion with D.
#include <gmix/plugin/plugin.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

namespace {
using namespace gmix;

class PrescribedMotion final : public Integrator {
public:
    explicit PrescribedMotion(Params& p) {
        T_ = p.get<Real>("period", 1.5, gt(0), "rotation period (s), counter-clockwise if > 0");
        D_ = p.get<Real>("D", 1e-4, ge(0), "axial diffusion coefficient (m^2/s)");
        L_ = p.get<Real>("length", 0.15, gt(0), "walls at z = 0 and z = L (m)");
        rng_.seed(static_cast<std::uint64_t>(p.get<int>("seed", 1, any(), "random seed")));
    }
    void pre(ParticleStore& P, Real dt) override {
        const Real w = 2 * std::numbers::pi / T_, c = std::cos(w * dt), s = std::sin(w * dt);
        std::normal_distribution<Real> nd(0, std::sqrt(2 * D_ * dt));
        for (std::size_t a = 0; a < P.size(); ++a) {
            Vec3& x = P.x[a];
            const Real x0 = x.x(), y0 = x.y();
            x.x() = c * x0 - s * y0;
            x.y() = s * x0 + c * y0;
            Real z = x.z() + nd(rng_);
            if (z < 0) z = -z;
            if (z > L_) z = 2 * L_ - z;
            x.z() = z;
            P.v[a] = Vec3(-w * x.y(), w * x.x(), 0);
        }
    }
    void post(ParticleStore&, Real) override {}
    void save_state(StateWriter& w) const override {
        std::ostringstream os;
        os << rng_;
        w.put("rng", os.str());
    }
    void load_state(const StateReader& r) override {
        std::istringstream is(r.string("rng"));
        is >> rng_;
    }

private:
    Real T_ = 1.5, D_ = 1e-4, L_ = 0.15;
    std::mt19937_64 rng_;
};
} // namespace

GMIX_PLUGIN("prescribed_motion", "0.1.0",
            GMIX_INTEGRATOR(PrescribedMotion, "prescribed_motion",
                            "test only: rigid rotation about z plus reflected axial Brownian "
                            "motion"))
