#pragma once
// Initial particle placement (kernel-private): the particles: block.
#include <gmix/scene/component.hpp>

#include <random>
#include <vector>

namespace gmix {

/// Reads every group of the particles: list and appends particles to P (core columns only).
/// Rejects positions overlapping earlier particles or any geometry element. Throws ConfigError
/// when a group cannot be placed, saying how many fit.
void place_particles(std::vector<Params>& groups, const std::vector<Species>& species,
                     const std::vector<Geometry*>& geoms, ParticleStore& P, std::mt19937_64& rng);

} // namespace gmix
