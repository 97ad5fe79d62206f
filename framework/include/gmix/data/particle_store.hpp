#pragma once
// ParticleStore: structure of arrays, one contiguous column per field.
// Always present: id, x, v, f, radius, mass, species. Only when some component declares it:
// omega, torque, inertia (rotation) and named extra columns (labels, observer state).
#include <gmix/core/types.hpp>
#include <gmix/io/state.hpp>

#include <map>
#include <span>
#include <string>
#include <vector>

namespace gmix {

enum class ColumnType { real, integer, vec3 };

struct GMIX_API ExtraColumn {
    ColumnType type = ColumnType::real;
    std::string owner; // component that declared it
    std::vector<Real> real;
    std::vector<std::int64_t> integer;
    std::vector<Vec3> vec3;
    std::size_t bytes_per_particle() const;
};

class GMIX_API ParticleStore {
public:
    std::size_t size() const { return id.size(); }
    bool has_rotation() const { return rotation_; }

    /// Allocate core (and, if enabled, angular) columns for n particles.
    void resize(std::size_t n);
    /// Called by resolve() when a component needs rotation.
    void enable_rotation();
    /// Add a named extra column; the name must be unique.
    ExtraColumn& add_column(const std::string& name, ColumnType type, const std::string& owner);
    ExtraColumn* column(const std::string& name);
    const ExtraColumn* column(const std::string& name) const;
    const std::map<std::string, ExtraColumn>& columns() const { return extra_; }

    /// Reorder every column: new position k holds the particle that was at order[k] (spatial
    /// sorting for cache locality; ids move with their particles).
    void permute(const std::vector<Index>& order);
    /// Checkpoint: every column, in storage order.
    void save(StateWriter& w) const;
    void load(const StateReader& r);
    /// Bytes per particle of every allocated column (for the composition report).
    std::vector<std::pair<std::string, std::size_t>> column_bytes() const;

    std::vector<std::int64_t> id;
    std::vector<Vec3> x, v, f;
    std::vector<Real> radius, mass, inv_mass;
    std::vector<std::int32_t> species;
    // rotation (empty unless enabled)
    std::vector<Vec3> omega, torque;
    std::vector<Real> inertia, inv_inertia;

private:
    bool rotation_ = false;
    std::map<std::string, ExtraColumn> extra_;
};

} // namespace gmix
