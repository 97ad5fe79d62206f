#include "engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gmix {

namespace {
/// Normal and tangential parts of the contact-point velocity; zero the slot outputs.
inline void split_velocity(BatchData& B, std::size_t m, const Vec3& vc, const Vec3& nrm) {
    const Real vn = vc.dot(nrm);
    B.vn[m] = vn;
    B.vt[m] = vc - vn * nrm;
    B.fn[m] = 0;
    B.ft[m].setZero();
}
} // namespace

void BatchData::reserve(std::size_t cap, bool rotation) {
    if (i.size() >= cap) return;
    cap = std::max<std::size_t>(cap, 16) * 5 / 4;
    i.resize(cap);
    j.resize(cap);
    row.resize(cap);
    pair.resize(cap);
    normal.resize(cap);
    vt.resize(cap);
    ft.resize(cap);
    overlap.resize(cap);
    rstar.resize(cap);
    mstar.resize(cap);
    vn.resize(cap);
    fn.resize(cap);
    if (rotation) {
        wrel.resize(cap);
        tr.resize(cap);
    }
}

ContactBatch BatchData::view(bool wall, Real dt, ContactStore& store, bool rotation) {
    ContactBatch b;
    b.n = n;
    b.wall = wall;
    b.dt = dt;
    b.i = i.data();
    b.j = j.data();
    b.row = row.data();
    b.pair = pair.data();
    b.normal = normal.data();
    b.overlap = overlap.data();
    b.rstar = rstar.data();
    b.mstar = mstar.data();
    b.vn = vn.data();
    b.vt = vt.data();
    b.wrel = rotation ? wrel.data() : nullptr;
    for (std::size_t h = 0; h < store.specs().size(); ++h)
        b.history[h] = store.history(static_cast<int>(h));
    b.fn = fn.data();
    b.ft = ft.data();
    b.tr = rotation ? tr.data() : nullptr;
    return b;
}

int ContactEngine::needs_rebuild(const ParticleStore& P, const std::vector<Geometry*>& G,
                                 Real t) const {
    // 2: particle pairs (and walls); 1: wall candidates only (a moving geometry, or particles
    // that moved since the last wall build); 0: nothing
    if (x_build_.size() != P.size() || x_walls_.size() != P.size()) return 2;
    const Real lim2 = 0.25 * skin * skin;
    const std::size_t n = P.size();
    bool walls = false;
    for (std::size_t a = 0; a < n; ++a) {
        if ((P.x[a] - x_build_[a]).squaredNorm() > lim2) return 2;
        walls = walls || (P.x[a] - x_walls_[a]).squaredNorm() > lim2;
    }
    for (const Geometry* g : G)
        if (g->max_surface_speed() * (t - t_walls_) > 0.5 * skin) walls = true;
    return walls ? 1 : 0;
}

void ContactEngine::make_grid(const ParticleStore& P) {
    const std::size_t n = P.size();
    {
        Aabb box;
        Real rmax = 0;
        for (std::size_t a = 0; a < n; ++a) {
            box.expand(P.x[a]);
            rmax = std::max(rmax, P.radius[a]);
        }
        Real h = 2 * rmax + skin;
        const Vec3 ext = box.hi - box.lo;
        auto dims_for = [&](Real hh) {
            std::array<std::int64_t, 3> d{};
            for (int k = 0; k < 3; ++k)
                d[k] = std::max<std::int64_t>(1, static_cast<std::int64_t>(ext[k] / hh) + 1);
            return d;
        };
        auto d = dims_for(h);
        const std::int64_t cap = std::max<std::int64_t>(64, 8 * static_cast<std::int64_t>(n));
        while (d[0] * d[1] * d[2] > cap) {
            h *= 1.26;
            d = dims_for(h);
        }
        const std::int64_t ncell = d[0] * d[1] * d[2];
        cell_of_.resize(n);
        cell_start_.assign(static_cast<std::size_t>(ncell + 1), 0);
        auto coord = [&](const Vec3& x, int k) {
            std::int64_t c = static_cast<std::int64_t>((x[k] - box.lo[k]) / h);
            return std::clamp<std::int64_t>(c, 0, d[k] - 1);
        };
        for (std::size_t a = 0; a < n; ++a) {
            const std::int64_t c =
                (coord(P.x[a], 2) * d[1] + coord(P.x[a], 1)) * d[0] + coord(P.x[a], 0);
            cell_of_[a] = c;
            ++cell_start_[static_cast<std::size_t>(c + 1)];
        }
        for (std::int64_t c = 0; c < ncell; ++c)
            cell_start_[static_cast<std::size_t>(c + 1)] +=
                cell_start_[static_cast<std::size_t>(c)];
        cell_items_.resize(n);
        {
            fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
            auto& fill = fill_;
            for (std::size_t a = 0; a < n; ++a)
                cell_items_[static_cast<std::size_t>(
                    fill[static_cast<std::size_t>(cell_of_[a])]++)] = static_cast<Index>(a);
        }
        lo_ = box.lo;
        h_ = h;
        dims_ = d;
    }
}

void ContactEngine::spatial_order(const ParticleStore& P, std::vector<Index>& order) {
    if (P.size() < 2) {
        order.assign(P.size(), 0);
        return;
    }
    make_grid(P);
    order.assign(cell_items_.begin(), cell_items_.end());
}

void ContactEngine::rebuild(const ParticleStore& P, const std::vector<Geometry*>& G, Real t,
                            ContactStore& pp, ContactStore& pw) {
    ++rebuilds;
    const std::size_t n = P.size();
    x_build_ = P.x;
    t_build_ = t;
    tmp_.clear();
    // ---- particle-particle: cell grid, cell size >= 2 Rmax + skin (any radius ratio)
    if (n > 1) {
        make_grid(P);
        const auto& d = dims_;
        auto coord = [&](const Vec3& x, int k) {
            std::int64_t c = static_cast<std::int64_t>((x[k] - lo_[k]) / h_);
            return std::clamp<std::int64_t>(c, 0, d[k] - 1);
        };
        for (std::size_t a = 0; a < n; ++a) {
            const std::int64_t cx = coord(P.x[a], 0), cy = coord(P.x[a], 1), cz = coord(P.x[a], 2);
            for (std::int64_t z = std::max<std::int64_t>(0, cz - 1);
                 z <= std::min(d[2] - 1, cz + 1); ++z)
                for (std::int64_t y = std::max<std::int64_t>(0, cy - 1);
                     y <= std::min(d[1] - 1, cy + 1); ++y)
                    for (std::int64_t x = std::max<std::int64_t>(0, cx - 1);
                         x <= std::min(d[0] - 1, cx + 1); ++x) {
                        const std::int64_t c = (z * d[1] + y) * d[0] + x;
                        for (Index q = cell_start_[static_cast<std::size_t>(c)];
                             q < cell_start_[static_cast<std::size_t>(c + 1)]; ++q) {
                            const Index b = cell_items_[static_cast<std::size_t>(q)];
                            if (P.id[static_cast<std::size_t>(b)] <= P.id[a]) continue;
                            const Real cut =
                                P.radius[a] + P.radius[static_cast<std::size_t>(b)] + skin;
                            if ((P.x[a] - P.x[static_cast<std::size_t>(b)]).squaredNorm() <
                                cut * cut) {
                                const std::uint64_t k = (static_cast<std::uint64_t>(a) << 32) |
                                                        static_cast<std::uint64_t>(b);
                                tmp_.push_back({k, {static_cast<Index>(a), b, -1}});
                            }
                        }
                    }
        }
    }
    std::sort(tmp_.begin(), tmp_.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    key_.resize(tmp_.size());
    ki_.resize(tmp_.size());
    kj_.resize(tmp_.size());
    ke_.resize(tmp_.size());
    for (std::size_t c = 0; c < tmp_.size(); ++c) {
        key_[c] = tmp_[c].first;
        ki_[c] = tmp_[c].second[0];
        kj_[c] = tmp_[c].second[1];
        ke_[c] = -1;
    }
    pp.replace(key_, ki_, kj_, ke_);

    pp_batch.reserve(pp.size(), P.has_rotation());
    rebuild_walls(P, G, t, pw);
}

void ContactEngine::rebuild_walls(const ParticleStore& P, const std::vector<Geometry*>& G, Real t,
                                  ContactStore& pw) {
    ++wall_rebuilds;
    const std::size_t n = P.size();
    x_walls_ = P.x;
    t_walls_ = t;
    // ---- particle-geometry: every element of every geometry against every particle
    key_.clear();
    ki_.clear();
    kj_.clear();
    ke_.clear();
    qe_.resize(n);
    qd_.resize(n);
    qn_.resize(n);
    qv_.resize(n);
    for (std::size_t g = 0; g < G.size(); ++g) {
        const int ne = G[g]->elements();
        for (int e = 0; e < ne; ++e) {
            std::fill(qe_.begin(), qe_.end(), static_cast<Index>(e));
            SphereBatch sb{n, P.x.data(), P.radius.data(), qe_.data()};
            SurfaceHits hits{qd_.data(), qn_.data(), qv_.data()};
            if (n) G[g]->query(sb, hits);
            for (std::size_t a = 0; a < n; ++a) {
                if (qd_[a] < P.radius[a] + skin) {
                    key_.push_back((static_cast<std::uint64_t>(g) << 56) |
                                   (static_cast<std::uint64_t>(e) << 32) |
                                   static_cast<std::uint64_t>(a));
                    ki_.push_back(static_cast<Index>(a));
                    kj_.push_back(static_cast<Index>(g));
                    ke_.push_back(static_cast<Index>(e));
                }
            }
        }
    }
    // keys are generated in (g, e) order and particle index order within a run; they are sorted
    // already when ids follow the storage order (the usual case), else sort by permutation
    if (!std::is_sorted(key_.begin(), key_.end())) {
        perm_.resize(key_.size());
        for (std::size_t c = 0; c < perm_.size(); ++c) perm_[c] = c;
        std::sort(perm_.begin(), perm_.end(),
                  [&](std::size_t a, std::size_t b) { return key_[a] < key_[b]; });
        k2_.resize(perm_.size());
        i2_.resize(perm_.size());
        j2_.resize(perm_.size());
        e2_.resize(perm_.size());
        for (std::size_t c = 0; c < perm_.size(); ++c) {
            k2_[c] = key_[perm_[c]];
            i2_[c] = ki_[perm_[c]];
            j2_[c] = kj_[perm_[c]];
            e2_[c] = ke_[perm_[c]];
        }
        key_.swap(k2_);
        ki_.swap(i2_);
        kj_.swap(j2_);
        ke_.swap(e2_);
    }
    pw.replace(key_, ki_, kj_, ke_);
    pw_batch.reserve(pw.size(), P.has_rotation());
}

void ContactEngine::kinematics(const ParticleStore& P, const std::vector<Geometry*>& G,
                               const std::vector<int>& geom_species, int n_species,
                               ContactStore& pp, ContactStore& pw) {
    const bool rot = P.has_rotation();
    // ---- particle-particle
    {
        BatchData& B = pp_batch;
        std::size_t m = 0;
        const std::size_t nc = pp.size();
        for (std::size_t c = 0; c < nc; ++c) {
            const std::size_t a = static_cast<std::size_t>(pp.i[c]);
            const std::size_t b = static_cast<std::size_t>(pp.j[c]);
            const Vec3 d = P.x[a] - P.x[b];
            const Real rs = P.radius[a] + P.radius[b];
            const Real d2 = d.squaredNorm();
            if (d2 >= rs * rs) {
                if (pp.touching[c]) {
                    pp.clear_history(c);
                    pp.touching[c] = 0;
                }
                continue;
            }
            pp.touching[c] = 1;
            const Real dist = std::sqrt(d2);
            const Vec3 nrm = dist > 0 ? Vec3(d / dist) : Vec3(0, 0, 1);
            const Real delta = rs - dist;
            B.i[m] = static_cast<Index>(a);
            B.j[m] = static_cast<Index>(b);
            B.row[m] = static_cast<Index>(c);
            B.pair[m] = P.species[a] * n_species + P.species[b];
            B.normal[m] = nrm;
            B.overlap[m] = delta;
            B.rstar[m] = P.radius[a] * P.radius[b] / rs;
            B.mstar[m] = P.mass[a] * P.mass[b] / (P.mass[a] + P.mass[b]);
            Vec3 vc = P.v[a] - P.v[b];
            if (rot) {
                // c - x_a = -(R_a - delta/2) n ; c - x_b = (R_b - delta/2) n
                vc += P.omega[a].cross(-(P.radius[a] - 0.5 * delta) * nrm) -
                      P.omega[b].cross((P.radius[b] - 0.5 * delta) * nrm);
                B.wrel[m] = P.omega[a] - P.omega[b];
                B.tr[m].setZero();
            }
            split_velocity(B, m, vc, nrm);
            ++m;
        }
        B.n = m;
    }
    // ---- particle-geometry (candidates are grouped by geometry)
    {
        BatchData& B = pw_batch;
        std::size_t m = 0;
        const std::size_t nc = pw.size();
        qx_.resize(nc);
        qr_.resize(nc);
        qe_.resize(std::max(qe_.size(), nc));
        qd_.resize(std::max(qd_.size(), nc));
        qn_.resize(std::max(qn_.size(), nc));
        qv_.resize(std::max(qv_.size(), nc));
        for (std::size_t c = 0; c < nc; ++c) {
            qx_[c] = P.x[static_cast<std::size_t>(pw.i[c])];
            qr_[c] = P.radius[static_cast<std::size_t>(pw.i[c])];
            qe_[c] = pw.element[c];
        }
        std::size_t c0 = 0;
        while (c0 < nc) {
            const Index g = pw.j[c0];
            std::size_t c1 = c0;
            while (c1 < nc && pw.j[c1] == g) ++c1;
            SphereBatch sb{c1 - c0, qx_.data() + c0, qr_.data() + c0, qe_.data() + c0};
            SurfaceHits hits{qd_.data() + c0, qn_.data() + c0, qv_.data() + c0};
            G[static_cast<std::size_t>(g)]->query(sb, hits);
            const Vec3 wg = rot ? G[static_cast<std::size_t>(g)]->angular_velocity() : Vec3::Zero();
            const int sg = geom_species[static_cast<std::size_t>(g)];
            for (std::size_t c = c0; c < c1; ++c) {
                const std::size_t a = static_cast<std::size_t>(pw.i[c]);
                const Real delta = P.radius[a] - qd_[c];
                if (delta <= 0) {
                    if (pw.touching[c]) {
                        pw.clear_history(c);
                        pw.touching[c] = 0;
                    }
                    continue;
                }
                pw.touching[c] = 1;
                const Vec3 nrm = qn_[c];
                B.i[m] = static_cast<Index>(a);
                B.j[m] = g;
                B.row[m] = static_cast<Index>(c);
                B.pair[m] = P.species[a] * n_species + sg;
                B.normal[m] = nrm;
                B.overlap[m] = delta;
                B.rstar[m] = P.radius[a];
                B.mstar[m] = P.mass[a];
                Vec3 vc = P.v[a] - qv_[c];
                if (rot) {
                    vc += P.omega[a].cross(-(P.radius[a] - 0.5 * delta) * nrm);
                    B.wrel[m] = P.omega[a] - wg;
                    B.tr[m].setZero();
                }
                split_velocity(B, m, vc, nrm);
                ++m;
            }
            c0 = c1;
        }
        B.n = m;
    }
}

void ContactEngine::assemble(ParticleStore& P, const std::vector<Geometry*>& G) {
    const bool rot = P.has_rotation();
    {
        const BatchData& B = pp_batch;
        for (std::size_t k = 0; k < B.n; ++k) {
            const std::size_t a = static_cast<std::size_t>(B.i[k]);
            const std::size_t b = static_cast<std::size_t>(B.j[k]);
            const Vec3 F = B.fn[k] * B.normal[k] + B.ft[k];
            P.f[a] += F;
            P.f[b] -= F;
            if (rot) {
                const Vec3 nxf = B.normal[k].cross(B.ft[k]);
                const Real h = 0.5 * B.overlap[k];
                P.torque[a] += -(P.radius[a] - h) * nxf + B.tr[k];
                P.torque[b] += -(P.radius[b] - h) * nxf - B.tr[k];
            }
        }
    }
    {
        const BatchData& B = pw_batch;
        loads_.assign(G.size(), WallLoads{});
        for (std::size_t k = 0; k < B.n; ++k) {
            const std::size_t a = static_cast<std::size_t>(B.i[k]);
            const Vec3 F = B.fn[k] * B.normal[k] + B.ft[k];
            P.f[a] += F;
            const Real lever = P.radius[a] - 0.5 * B.overlap[k];
            WallLoads& L = loads_[static_cast<std::size_t>(B.j[k])];
            const Vec3 cpt = P.x[a] - lever * B.normal[k];
            L.force -= F;
            L.torque -= cpt.cross(F);
            if (rot) {
                P.torque[a] += -lever * B.normal[k].cross(B.ft[k]) + B.tr[k];
                L.torque -= B.tr[k];
            }
        }
        for (std::size_t g = 0; g < G.size(); ++g) G[g]->accept_loads(loads_[g]);
    }
}

std::vector<std::pair<std::int64_t, std::int64_t>> brute_force_pairs(const ParticleStore& P,
                                                                     Real skin) {
    std::vector<std::pair<std::int64_t, std::int64_t>> out;
    for (std::size_t a = 0; a < P.size(); ++a)
        for (std::size_t b = 0; b < P.size(); ++b) {
            if (P.id[b] <= P.id[a]) continue;
            const Real cut = P.radius[a] + P.radius[b] + skin;
            if ((P.x[a] - P.x[b]).squaredNorm() < cut * cut) out.push_back({P.id[a], P.id[b]});
        }
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace gmix
