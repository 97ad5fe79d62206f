#pragma once
// Particle size distributions: a cumulative volume table
// (d, Q3) with tails and a size scale, or discrete classes; exact volume -> number conversion and
// stratified, shuffled sampling.
#include <gmix/core/types.hpp>

#include <random>
#include <string>
#include <vector>

namespace gmix {

struct Psd {
    struct Class {
        Real a = 0, b = 0; // diameter range (m); a == b: a point mass
        Real dq = 0;       // volume fraction
        Real p = 0;        // number fraction
    };
    std::vector<Class> classes;
    bool mercury_approx = false;

    /// From a cumulative volume table (diameters in m before scaling, ascending; Q3 in [0, 1]).
    /// lower_tail: linear | clip; upper_tail: point_mass | linear; conversion: exact |
    /// mercury_approx.
    static Psd from_table(const std::vector<Real>& d, const std::vector<Real>& q3, Real size_scale,
                          const std::string& lower_tail, const std::string& upper_tail,
                          const std::string& conversion);
    /// Discrete diameters with volume fractions (normalised).
    static Psd from_classes(const std::vector<Real>& d, const std::vector<Real>& volume_fraction,
                            Real size_scale);

    Real d_min() const;
    Real d_max() const;
    /// Mean particle volume (m^3) and number-mean diameter (m).
    Real mean_volume() const;
    Real mean_diameter() const;
    /// Volume-weighted quantile: the diameter below which a fraction q of the solid volume lies.
    Real volume_quantile(Real q) const;
    /// Stratified sample of n diameters (class counts round(P_k n), random inside a class),
    /// shuffled.
    std::vector<Real> sample(std::size_t n, std::mt19937_64& rng) const;
    /// Diameters whose total solid volume equals v_target within half of one particle volume.
    std::vector<Real> sample_volume(Real v_target, std::mt19937_64& rng) const;
};

} // namespace gmix
