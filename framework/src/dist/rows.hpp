#pragma once
// Particles and contacts as byte rows, for moving them between the processes of a distributed
// run: a particle row holds every column of the store (the extra columns included), so that a
// particle that changes owner arrives exactly as it left.
#include "comm.hpp"

#include <gmix/data/particle_store.hpp>

#include <cstring>
#include <vector>

namespace gmix::dist {

/// Calls f on every column of P that holds one value per particle (the rotation columns with
/// rotation, an extra column's vector of its type), in a fixed order.
template <class F>
void for_each_column(ParticleStore& P, F&& f) {
    f(P.id);
    f(P.x);
    f(P.v);
    f(P.f);
    f(P.radius);
    f(P.mass);
    f(P.inv_mass);
    f(P.species);
    if (P.has_rotation()) {
        f(P.omega);
        f(P.torque);
        f(P.inertia);
        f(P.inv_inertia);
    }
    for (const auto& [name, col] : P.columns()) {
        ExtraColumn& c = *P.column(name);
        if (c.type == ColumnType::real) f(c.real);
        if (c.type == ColumnType::integer) f(c.integer);
        if (c.type == ColumnType::vec3) f(c.vec3);
    }
}

/// The bytes of one particle row.
inline std::size_t row_bytes(ParticleStore& P) {
    std::size_t b = 0;
    for_each_column(P,
                    [&](auto& v) { b += sizeof(typename std::decay_t<decltype(v)>::value_type); });
    return b;
}

/// The rows of the particles idx[0..], one after another, into out (its memory reused).
inline void pack_rows(ParticleStore& P, const std::vector<Index>& idx,
                      std::vector<unsigned char>& out) {
    const std::size_t B = row_bytes(P);
    out.resize(B * idx.size());
    std::size_t off = 0;
    for_each_column(P, [&](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        for (std::size_t k = 0; k < idx.size(); ++k)
            std::memcpy(out.data() + k * B + off, &v[static_cast<std::size_t>(idx[k])], sizeof(T));
        off += sizeof(T);
    });
}
inline std::vector<unsigned char> pack_rows(ParticleStore& P, const std::vector<Index>& idx) {
    std::vector<unsigned char> out;
    pack_rows(P, idx, out);
    return out;
}

/// Append the rows of buf (packed by pack_rows from a store of the same columns) to P.
inline void append_rows(ParticleStore& P, const std::vector<unsigned char>& buf) {
    const std::size_t B = row_bytes(P), n0 = P.size(), m = B ? buf.size() / B : 0;
    P.resize(n0 + m);
    std::size_t off = 0;
    for_each_column(P, [&](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        for (std::size_t k = 0; k < m; ++k)
            std::memcpy(static_cast<void*>(&v[n0 + k]), buf.data() + k * B + off, sizeof(T));
        off += sizeof(T);
    });
}

/// Send row k (bytes [k B, (k + 1) B) of rows, k < n) to every rank in to[k]; the rows this
/// rank receives, in the order (source rank, send order), into got (sbuf: the send buffer;
/// both keep their memory between calls, so that a warm exchange does not fault pages in).
inline void exchange_bytes(const Comm& c, const std::vector<unsigned char>& rows, std::size_t B,
                           const std::vector<std::vector<int>>& to, std::size_t n,
                           std::vector<unsigned char>& sbuf, std::vector<unsigned char>& got) {
    const auto P = static_cast<std::size_t>(c.size());
    std::vector<int> scount(P, 0), rcount(P, 0), sdisp(P, 0), rdisp(P, 0);
    for (std::size_t k = 0; k < n; ++k)
        for (int q : to[k]) scount[static_cast<std::size_t>(q)] += static_cast<int>(B);
    MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, c.native());
    for (std::size_t q = 1; q < P; ++q) {
        sdisp[q] = sdisp[q - 1] + scount[q - 1];
        rdisp[q] = rdisp[q - 1] + rcount[q - 1];
    }
    sbuf.resize(static_cast<std::size_t>(sdisp[P - 1] + scount[P - 1]));
    got.resize(static_cast<std::size_t>(rdisp[P - 1] + rcount[P - 1]));
    std::vector<int> fill = sdisp;
    for (std::size_t k = 0; k < n; ++k)
        for (int q : to[k]) {
            std::memcpy(sbuf.data() + fill[static_cast<std::size_t>(q)], rows.data() + k * B, B);
            fill[static_cast<std::size_t>(q)] += static_cast<int>(B);
        }
    MPI_Alltoallv(sbuf.data(), scount.data(), sdisp.data(), MPI_BYTE, got.data(), rcount.data(),
                  rdisp.data(), MPI_BYTE, c.native());
}
inline std::vector<unsigned char> exchange_bytes(const Comm& c,
                                                 const std::vector<unsigned char>& rows,
                                                 std::size_t B,
                                                 const std::vector<std::vector<int>>& to) {
    std::vector<unsigned char> sbuf, got;
    exchange_bytes(c, rows, B, to, to.size(), sbuf, got);
    return got;
}

} // namespace gmix::dist
