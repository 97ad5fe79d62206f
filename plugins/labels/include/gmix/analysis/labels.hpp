#pragma once
// The mixing labels (docs/methods.md), shared by lacey (which measures their mixing), transport
// and h5md_writer (which stores them per frame for pictures), and installed for out-of-tree
// observers: at the labelling time every particle is 'red' (1) or 'blue' (0) by its position,
// and keeps that label by id.
#include <gmix/data/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace gmix::labels {

struct SplitLabels {
    std::vector<std::int8_t> by_id; // id -> 1 red, 0 blue
    Real split = NAN;               // the split coordinate (axial: m along the axis; radial: m)
    Real red_fraction = NAN;        // red mass fraction
};

/// Storage indices of the particles in order of id (ids are unique): ParticleStore::id_order.
inline void id_order(const ParticleStore& P, std::vector<std::size_t>& order) {
    P.id_order(order);
}

/// axial: red below the split along the axis; radial: red outside (blue inner, r <= r_split).
/// split: "midplane" (of [lo, hi]), "mass_median", or "value" (then value is the coordinate);
/// radial always splits at the mass median of the distance from the axis.
inline SplitLabels split(const ParticleStore& P, bool axial, int axis, const std::string& split,
                         Real value, Real lo, Real hi) {
    SplitLabels L;
    const std::size_t n = P.size();
    std::int64_t maxid = 0;
    for (auto id : P.id) maxid = std::max(maxid, id);
    L.by_id.assign(static_cast<std::size_t>(maxid + 1), 0);
    // work in order of id, so that the labels do not depend on the storage order
    std::vector<std::size_t> o;
    id_order(P, o);
    std::vector<Real> c(n), mass(n);
    std::vector<std::int64_t> ids(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3& x = P.x[o[k]];
        c[k] = axial ? x[axis] : std::hypot(x[axis == 0 ? 1 : 0], x[axis == 2 ? 1 : 2]);
        mass[k] = P.mass[o[k]];
        ids[k] = P.id[o[k]];
    }
    Real mt = 0;
    for (Real m : mass) mt += m;
    Real s = value;
    if (!axial || split == "mass_median") {
        std::vector<std::size_t> idx(n);
        std::iota(idx.begin(), idx.end(), 0);
        std::stable_sort(idx.begin(), idx.end(),
                         [&](std::size_t a, std::size_t b) { return c[a] < c[b]; });
        Real acc = 0;
        s = n ? c[idx.back()] : 0;
        for (std::size_t i : idx) {
            acc += mass[i];
            if (acc >= 0.5 * mt) {
                s = c[i];
                break;
            }
        }
    } else if (split == "midplane") {
        s = 0.5 * (lo + hi);
    }
    Real mr = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const bool red = axial ? c[i] < s : c[i] > s;
        L.by_id[static_cast<std::size_t>(ids[i])] = red;
        if (red) mr += mass[i];
    }
    L.split = s;
    L.red_fraction = mt > 0 ? mr / mt : NAN;
    return L;
}

} // namespace gmix::labels
