#pragma once
// Particle placement (kernel-private): the particles: block. Groups are placed at build time
// (random fill, lattice, explicit) or inserted during the run in batches (insert:), from a size
// list drawn up front (fixed, uniform, PSD table, discrete classes) and shuffled.
#include <gmix/core/psd.hpp>
#include <gmix/scene/component.hpp>

#include <optional>
#include <random>
#include <vector>

namespace gmix {

class Inserter {
public:
    struct Group {
        Params p;
        int species = 0;
        std::vector<Real> radii; // in insertion order
        std::string placement;
        Vec3 lo, hi, vel;
        Real spread = 0;
        std::vector<Vec3> positions, velocities, omegas;
        std::vector<std::int64_t> file_ids; // placement file: the atom ids, in order
        std::int64_t attempts = 2000;
        Real spacing = 0;
        Real cyl_radius = 0; // > 0: the region is also inside this cylinder about the z axis
        Real r_min_bound = 0;
        std::optional<Psd> psd;
        // dynamic insertion
        bool dynamic = false;
        Real start = 0, interval = 0.01, duration = 0, wall_margin = 0;
        std::size_t per_event = 0;
        bool fill_floor = false;
        Real fill_phi = 0.55, fill_radius = 0, fill_length = 0, max_drop = 0;
        std::size_t next = 0;
        Real next_time = 0, inserted_solid = 0, last_time = -1;
        std::size_t events = 0;
    };

    /// Bounds checked before any particle is sampled: a hard ceiling on the number of
    /// particles, and the memory a run of that many would need against what the machine has.
    struct Limits {
        double max_particles = 1e9;
        double bytes_per_particle = 2560; // measured resident size of a stirred-bed run
        double available_bytes = 0;       // 0: unknown (no check)
        bool memory_error = true;         // false: only warn
        std::vector<std::string>* warnings = nullptr;
        double abort_overlap = 0.5; // given positions may overlap a wall by at most this x R
    };
    Limits limits;

    void parse(std::vector<Params>& groups, const std::vector<Species>& species,
               std::mt19937_64& rng);
    /// Place every group without insert: (all must fit; the error says how many did).
    void place_initial(const std::vector<Geometry*>& geoms, ParticleStore& P,
                       const std::vector<Species>& species, std::mt19937_64& rng);
    bool pending() const;
    bool due(Real t) const;
    /// Insert the batches that are due at time t; returns the number of particles added.
    std::size_t insert_due(Real t, const std::vector<Geometry*>& geoms, ParticleStore& P,
                           const std::vector<Species>& species, std::mt19937_64& rng,
                           const Vec3& g);
    /// Every particle that will exist (placed and queued): radius, species.
    std::vector<Real> planned_radius() const;
    std::vector<int> planned_species() const;
    /// Smallest radius each species can have (PSD lower bound, not the smallest sample).
    std::vector<Real> species_r_min(std::size_t n_species) const;
    std::string report(const std::vector<Species>& species) const;
    const std::vector<Group>& groups() const { return groups_; }
    /// Checkpoint: the progress of every insertion group.
    void save(StateWriter& w) const;
    void load(const StateReader& r);

private:
    std::vector<Group> groups_;
};

/// Flat fill level y_s of a horizontal cylinder (radius R, axis z through the origin) filled to
/// the volume fraction f (hsbr.md section 6): (alpha - sin alpha) / (2 pi) = f, y_s = -R
/// cos(alpha/2).
GMIX_API Real cylinder_fill_level(Real f, Real R);

} // namespace gmix
