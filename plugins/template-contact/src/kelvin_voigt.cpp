// Template for third-party contact laws: a linear spring with a viscous dashpot of given
// stiffness k and damping coefficient gamma (the Kelvin-Voigt model), F_n = k delta - gamma v_n.
#include <gmix/contact/law.hpp>

#include <cmath>
#include <numbers>

namespace {
using namespace gmix;

struct KelvinVoigt {
    static constexpr const char* name = "kelvin_voigt"; // the law's name (the registry's parts)
    static constexpr unsigned slots = slot_normal | slot_damping;

    KelvinVoigt(Params& p, const LawSetup&)
        : k(p.get<Real>("k", gt(0), "spring stiffness (N/m)")),
          gamma(p.get<Real>("gamma", 0.0, ge(0), "dashpot coefficient (kg/s)")) {}

    void bind(const BindContext& ctx) {
        // the lightest pair that can occur: two particles of the smallest radius of any species
        m_light = kInf;
        for (std::size_t s = 0; s < ctx.n_species(); ++s) {
            const Real r = (*ctx.species_r_min)[s];
            if (std::isfinite(r))
                m_light = std::min(m_light, 0.5 * 4.0 / 3.0 * std::numbers::pi *
                                                (*ctx.species)[s].density * r * r * r);
        }
    }
    void force(ContactBatch& b, const Contact& c) const {
        b.fn[c.k] += k * b.overlap[c.k] - gamma * b.vn[c.k];
    }
    Real energy(const ContactBatch& b, const Contact& c) const {
        return 0.5 * k * b.overlap[c.k] * b.overlap[c.k];
    }
    TimeScales time_scales(Real) const {
        TimeScales t; // undamped half period of the lightest pair: a lower bound
        t.collision = std::isfinite(m_light) ? std::numbers::pi * std::sqrt(m_light / k) : kInf;
        t.detail = "kelvin_voigt: shortest contact pi sqrt(m*/k) of the lightest pair";
        return t;
    }

    Real k, gamma;
    Real m_light = kInf;
};
} // namespace

GMIX_PLUGIN("kelvin_voigt", "1.0.0",
            GMIX_LAWS("kelvin_voigt", "linear spring and viscous dashpot (Kelvin-Voigt)",
                      KelvinVoigt))
