#pragma once
// The built-in particle sources: a group of particles placed at build time in a region (random
// non-overlapping fill or a simple cubic lattice), at given positions (explicit, or a LAMMPS data
// file), or inserted in batches during the run (random with insert:). The sizes come from a fixed
// radius, a uniform range, a cumulative volume table (PSD) or discrete classes, drawn up front.
#include "psd.hpp"

#include <gmix/plugin/plugin.hpp>

#include <optional>
#include <string>
#include <vector>

namespace gmix {

class PlacementSource : public Source {
public:
    PlacementSource(Params& p, std::string placement);
    void plan(const SourceContext& ctx) override;
    const std::vector<Real>& planned_radius() const override { return radii_; }
    Real min_radius() const override;
    void place_initial(ParticleStore& P, const SourceContext& ctx) override;
    Real next_time() const override;
    std::size_t insert(Real t, ParticleStore& P, const SourceContext& ctx) override;
    std::string report() const override;
    void save_state(StateWriter& w) const override;
    void load_state(const StateReader& r) override;

private:
    void parse_amount(Params& p);
    void parse_radius(Params& p);
    void parse_region_and_velocity(Params& p);
    void parse_insert(Params& p);
    enum class Size { given, fixed, uniform, distribution };
    void plan_sizes(const SourceContext& ctx);
    void plan_insertion();
    void append(ParticleStore& P, const Vec3& x, const Vec3& v, Real r, Real mass) const;

    Params p_;
    std::string placement_;
    int species_ = 0;
    std::string species_name_;
    Real rho_ = 0;
    // how many: count, mass or solid_volume; explicit and file: the positions
    std::optional<std::int64_t> count_;
    std::optional<Real> mass_, solid_volume_;
    std::string amount_ = "count";
    std::string file_; // data file, resolved against the config's folder
    // sizes
    Size size_ = Size::given;
    Real r_fixed_ = 0, u_lo_ = 0, u_hi_ = 0;
    std::optional<Psd> psd_;
    std::vector<Real> radii_; // in creation order
    Real r_min_bound_ = 0;
    // placement
    Vec3 lo_{0, 0, 0}, hi_{0, 0, 0}, vel_{0, 0, 0};
    Real spread_ = 0, spacing_ = 0, cyl_radius_ = 0;
    std::int64_t attempts_ = 2000;
    std::vector<Vec3> positions_, velocities_, omegas_;
    std::vector<std::int64_t> file_ids_;  // data file: the atom ids, in order
    std::vector<std::size_t> file_lines_; // data file: the line of each atom
    int atom_type_ = 0;                   // data file: the atom type read (0: the only one)
    // insertion during the run
    bool dynamic_ = false;
    Real start_ = 0, interval_ = 0.01, duration_ = 0, wall_margin_ = 0;
    std::size_t per_event_ = 0;
    bool fill_floor_ = false;
    Real fill_phi_ = 0.55, fill_radius_ = 0, fill_length_ = 0, max_drop_ = 0;
    // run state (checkpointed)
    std::size_t next_ = 0, events_ = 0;
    Real next_time_ = 0, inserted_solid_ = 0, last_time_ = -1;
};

/// Flat fill level y_s of a horizontal cylinder (radius R, axis z through the origin) holding
/// the volume fraction f of its cross-section: (alpha - sin alpha) / (2 pi) = f,
/// y_s = -R cos(alpha / 2).
Real cylinder_fill_level(Real f, Real R);

} // namespace gmix
