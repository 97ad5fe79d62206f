#pragma once
// ParticleStore: structure of arrays, one contiguous column per field.
// Always present: id, x, v, f, radius, mass, species. Only when some component declares it:
// omega, torque, inertia (rotation) and named extra columns (labels, observer state).
#include <gmix/core/types.hpp>
#include <gmix/io/state.hpp>

#include <algorithm>
#include <map>
#include <numeric>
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
    std::int64_t integer_fill = 0; // an integer column's value for a new particle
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
    /// fill: an integer column's value for new particles (e.g. -1: not labelled yet).
    ExtraColumn& add_column(const std::string& name, ColumnType type, const std::string& owner,
                            std::int64_t fill = 0);
    ExtraColumn* column(const std::string& name);
    const ExtraColumn* column(const std::string& name) const;
    const std::map<std::string, ExtraColumn>& columns() const { return extra_; }

    /// Reorder every column: new position k holds the particle that was at order[k] (spatial
    /// sorting for cache locality; ids move with their particles).
    void permute(const std::vector<Index>& order);
    /// Checkpoint: every column, in storage order.
    void save(StateWriter& w) const;
    void load(const StateReader& r);
    /// The storage indices in id order (order[k]: the index of the k-th smallest id; ids are
    /// unique), the one order every sum that must not depend on the storage order walks. O(n)
    /// when the ids are already in order or dense (as the kernel numbers them), a sort otherwise.
    /// scratch is reused between calls, so a caller that keeps both allocates nothing per step.
    template <class I>
    void id_order(std::vector<I>& order, std::vector<I>& scratch) const;
    template <class I>
    void id_order(std::vector<I>& order) const {
        std::vector<I> scratch;
        id_order(order, scratch);
    }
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

template <class I>
void ParticleStore::id_order(std::vector<I>& order, std::vector<I>& scratch) const {
    const std::size_t n = size();
    order.resize(n);
    bool sorted = true;
    std::int64_t hi = -1;
    for (std::size_t a = 0; a < n; ++a) {
        if (a > 0 && id[a - 1] >= id[a]) sorted = false;
        hi = std::max(hi, id[a]);
    }
    if (sorted) {
        std::iota(order.begin(), order.end(), I{0});
        return;
    }
    if (hi < 2 * static_cast<std::int64_t>(n) + 16) { // dense ids: scatter by id
        scratch.assign(static_cast<std::size_t>(hi + 1), static_cast<I>(-1));
        for (std::size_t a = 0; a < n; ++a)
            scratch[static_cast<std::size_t>(id[a])] = static_cast<I>(a);
        std::size_t k = 0;
        for (I a : scratch)
            if (a != static_cast<I>(-1)) order[k++] = a;
        return;
    }
    std::iota(order.begin(), order.end(), I{0});
    std::sort(order.begin(), order.end(), [&](I u, I v) {
        return id[static_cast<std::size_t>(u)] < id[static_cast<std::size_t>(v)];
    });
}

} // namespace gmix
