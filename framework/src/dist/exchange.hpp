#pragma once
// Moving particle rows between the processes of a distributed run: migration to a new owner
// and ghost copies to the neighbours of a process's box. Rows are trivially copyable records;
// what arrives is in the order (source rank, send order), which no result depends on.
#include "comm.hpp"
#include "rcb.hpp"
#include "rows.hpp"

#include <cstring>
#include <type_traits>
#include <vector>

namespace gmix::dist {

/// Send row k to every rank in to[k]; returns the rows this rank receives.
template <class Row>
std::vector<Row> exchange(const Comm& c, const std::vector<Row>& rows,
                          const std::vector<std::vector<int>>& to) {
    static_assert(std::is_trivially_copyable_v<Row>);
    std::vector<unsigned char> b(rows.size() * sizeof(Row));
    if (!rows.empty()) std::memcpy(b.data(), rows.data(), b.size());
    const std::vector<unsigned char> r = exchange_bytes(c, b, sizeof(Row), to);
    std::vector<Row> got(r.size() / sizeof(Row));
    if (!got.empty()) std::memcpy(got.data(), r.data(), r.size());
    return got;
}

/// The distance from x to box b (0 inside).
inline Real distance_to(const Aabb& b, const Vec3& x) {
    Real s = 0;
    for (int k = 0; k < 3; ++k) {
        const Real d = std::max({b.lo[k] - x[k], Real(0), x[k] - b.hi[k]});
        s += d * d;
    }
    return std::sqrt(s);
}

/// The ranks other than self whose box lies within reach of x: those that need a ghost copy
/// of a particle at x (reach: its radius + the largest radius + the skin).
inline std::vector<int> halo_ranks(const Partition& p, const Vec3& x, Real reach, int self) {
    std::vector<int> out;
    for (std::size_t q = 0; q < p.boxes.size(); ++q)
        if (static_cast<int>(q) != self && distance_to(p.boxes[q], x) < reach)
            out.push_back(static_cast<int>(q));
    return out;
}

} // namespace gmix::dist
