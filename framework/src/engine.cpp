#include "engine.hpp"
#include "parallel.hpp"

#include <gmix/contact/lanes.hpp>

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

std::size_t BatchData::first_as_i(std::size_t p) const {
    const auto end = i.begin() + static_cast<std::ptrdiff_t>(n);
    return static_cast<std::size_t>(std::lower_bound(i.begin(), end, static_cast<Index>(p)) -
                                    i.begin());
}

void BatchData::zero_row(bool wall, bool fused) {
    // the contacts that do not touch point at this row in the assembly, which adds it without a
    // branch: its terms are zeros signed so that adding (or subtracting) them leaves every sum's
    // bits as they are (x + (-0) = x and x - (+0) = x for every x, signed zeros included)
    if (i.empty()) return;
    const std::size_t k = sentinel();
    const Real z = wall ? -0.0 : 0.0; // walls add fn n + ft; pairs as j subtract it
    fn[k] = 0;
    overlap[k] = 0;
    normal[k] = Vec3(z, z, z);
    ft[k] = Vec3(z, z, z);
    if (!tr.empty()) tr[k] = wall ? Vec3(-0.0, -0.0, -0.0) : Vec3::Zero();
    if (fused) {
        fsum[k].setZero();
        tj[k] = Vec3(-0.0, -0.0, -0.0);
    }
}

void BatchData::reserve_fused(std::size_t cap) {
    if (fsum.size() >= cap) return;
    fsum.resize(cap);
    ti.resize(cap);
    tj.resize(cap);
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
    const Real lim2 = rebuild_fraction * rebuild_fraction * skin * skin;
    const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(P.size());
    int full = 0, walls = 0;
#pragma omp parallel for reduction(max : full, walls) schedule(static) if (P.size() > par::kMinWork)
    for (std::ptrdiff_t a = 0; a < n; ++a) {
        const auto k = static_cast<std::size_t>(a);
        if ((P.x[k] - x_build_[k]).squaredNorm() > lim2) full = 1;
        if ((P.x[k] - x_walls_[k]).squaredNorm() > lim2) walls = 1;
    }
    if (full) return 2;
    for (const Geometry* g : G)
        if (g->max_surface_speed() * (t - t_walls_) > rebuild_fraction * skin) walls = 1;
    return walls ? 1 : 0;
}

namespace {
/// The box of the particle centres, the radius range and the id range: per thread over
/// contiguous chunks, then combined (minima and maxima: the same for every thread count).
struct GridBounds {
    Aabb box;
    Real rmax = 0, rmin = kInf;
    std::int64_t id_lo = 0, id_hi = 0;
    void add(const GridBounds& o) {
        box.lo = box.lo.cwiseMin(o.box.lo);
        box.hi = box.hi.cwiseMax(o.box.hi);
        rmax = std::max(rmax, o.rmax);
        rmin = std::min(rmin, o.rmin);
        id_lo = std::min(id_lo, o.id_lo);
        id_hi = std::max(id_hi, o.id_hi);
    }
};

GridBounds grid_bounds(const ParticleStore& P) {
    const std::size_t n = P.size();
    const int T = par::max_threads();
    std::vector<GridBounds> part(static_cast<std::size_t>(T));
#pragma omp parallel num_threads(T) if (n > par::kMinWork)
    {
        const auto [a0, a1] = par::chunk(n, par::thread_id(), par::team_size());
        GridBounds& q = part[static_cast<std::size_t>(par::thread_id())];
        for (std::size_t a = a0; a < a1; ++a) {
            q.box.expand(P.x[a]);
            q.rmax = std::max(q.rmax, P.radius[a]);
            q.rmin = std::min(q.rmin, P.radius[a]);
            q.id_lo = std::min(q.id_lo, P.id[a]);
            q.id_hi = std::max(q.id_hi, P.id[a]);
        }
    }
    GridBounds all;
    for (const GridBounds& q : part) all.add(q);
    return all;
}
} // namespace

void ContactEngine::make_grid(const ParticleStore& P) {
    const std::size_t n = P.size();
    const GridBounds gb = grid_bounds(P);
    const Aabb& box = gb.box;
    // the contact keys hold a partner's id in 32 bits (one value marks the end of a run)
    if (gb.id_lo < 0 || gb.id_hi >= static_cast<std::int64_t>(kRunEnd))
        throw RuntimeError(fmt::format("particle ids must lie in [0, {}) for the neighbour "
                                       "search; found {}",
                                       kRunEnd, gb.id_lo < 0 ? gb.id_lo : gb.id_hi));
    // plain: one cell reaches any partner (2 R_max + skin); fine: cells of the smallest pair's
    // cutoff (2 R_min + skin), each particle scans as many as its own reach R + R_max + skin needs
    Real h = fine_grid ? 2 * gb.rmin + skin : 2 * gb.rmax + skin;
    rmax_ = gb.rmax;
    const Vec3 ext = box.hi - box.lo;
    auto dims_for = [&](Real hh) {
        std::array<std::int64_t, 3> d{};
        for (int k = 0; k < 3; ++k)
            d[k] = std::max<std::int64_t>(
                1, static_cast<std::int64_t>(std::min<Real>(ext[k] / hh, 1e15)) + 1);
        return d;
    };
    auto d = dims_for(h);
    const std::int64_t cap = std::max<std::int64_t>(64, 8 * static_cast<std::int64_t>(n));
    // the product in double: a few particles in a huge box overflow it in integers
    auto cells = [](const std::array<std::int64_t, 3>& e) {
        return static_cast<double>(e[0]) * static_cast<double>(e[1]) * static_cast<double>(e[2]);
    };
    while (cells(d) > static_cast<double>(cap)) {
        h *= 1.26;
        d = dims_for(h);
    }
    lo_ = box.lo;
    h_ = h;
    dims_ = d;
    bin_cells(P);
}

void ContactEngine::bin_cells(const ParticleStore& P) {
    // each particle's cell (in parallel), a stable counting sort by cell (serial: n increments
    // and the prefix over the cells), and the binned copies in cell order (in parallel)
    const std::size_t n = P.size();
    const auto& d = dims_;
    const std::int64_t ncell = d[0] * d[1] * d[2];
    cell_of_.resize(n);
    const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (n > par::kMinWork)
    for (std::ptrdiff_t s = 0; s < sn; ++s) {
        const auto a = static_cast<std::size_t>(s);
        auto coord = [&](int k) {
            const auto c = static_cast<std::int64_t>((P.x[a][k] - lo_[k]) / h_);
            return std::clamp<std::int64_t>(c, 0, d[k] - 1);
        };
        cell_of_[a] = (coord(2) * d[1] + coord(1)) * d[0] + coord(0);
    }
    cell_start_.assign(static_cast<std::size_t>(ncell + 1), 0);
    for (std::size_t a = 0; a < n; ++a) ++cell_start_[static_cast<std::size_t>(cell_of_[a] + 1)];
    for (std::int64_t c = 0; c < ncell; ++c)
        cell_start_[static_cast<std::size_t>(c + 1)] += cell_start_[static_cast<std::size_t>(c)];
    cell_items_.resize(n);
    fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t a = 0; a < n; ++a)
        cell_items_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(cell_of_[a])]++)] =
            static_cast<Index>(a);
    binned_.resize(n);
#pragma omp parallel for schedule(static) if (n > par::kMinWork)
    for (std::ptrdiff_t s = 0; s < sn; ++s) {
        const auto q = static_cast<std::size_t>(s);
        const auto a = static_cast<std::size_t>(cell_items_[q]);
        binned_[q] = {P.x[a].x(), P.x[a].y(), P.x[a].z(), P.radius[a], P.id[a]};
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

std::size_t ContactEngine::partners(const ParticleStore& P, std::size_t a,
                                    std::vector<std::uint64_t>& out, std::size_t used) const {
    // the partners of a with a larger id within its reach, appended to out from used as
    // (id << 32 | index): sorted as integers, they are in id order. Only the cells that the box
    // of a's reach (R_a + R_max + skin, padded far beyond round-off) overlaps are scanned, and of
    // their rows only those whose slab lies within the reach: a partner within the cutoff lies
    // in one of them (the cell of a position is monotone in it), so the list is the full scan's
    const auto& d = dims_;
    const Vec3 xa = P.x[a];
    const Real ra = P.radius[a];
    const Real reach = (ra + rmax_ + skin) * (1 + 1e-12) + 1e-9 * h_;
    auto cell = [&](Real x, int k) {
        const auto c = static_cast<std::int64_t>(std::floor((x - lo_[k]) / h_));
        return std::clamp<std::int64_t>(c, 0, d[k] - 1);
    };
    // the distance from a to the slab of cells c along axis k (0 inside it)
    auto gap = [&](std::int64_t c, int k) {
        const Real s0 = lo_[k] + static_cast<Real>(c) * h_, s1 = s0 + h_;
        return std::max<Real>({Real(0), s0 - xa[k], xa[k] - s1});
    };
    const std::int64_t x0 = cell(xa.x() - reach, 0), x1 = cell(xa.x() + reach, 0);
    const std::int64_t y0 = cell(xa.y() - reach, 1), y1 = cell(xa.y() + reach, 1);
    const std::int64_t z0 = cell(xa.z() - reach, 2), z1 = cell(xa.z() + reach, 2);
    const std::int64_t ida = P.id[a];
    const Real reach2 = reach * reach;
    for (std::int64_t z = z0; z <= z1; ++z) {
        const Real gz = gap(z, 2);
        for (std::int64_t y = y0; y <= y1; ++y) {
            const Real gy = gap(y, 1);
            // the edge rows clamp everything beyond the box into them: never skipped
            if (gy * gy + gz * gz > reach2 && y > 0 && y < d[1] - 1 && z > 0 && z < d[2] - 1)
                continue;
            // the cells x0..x1 of one row are contiguous in cell order: one
            // streaming pass over their particles' binned copies, without branches
            const std::int64_t row = (z * d[1] + y) * d[0];
            const auto q0 = static_cast<std::size_t>(
                           cell_start_[static_cast<std::size_t>(row + x0)]),
                       q1 = static_cast<std::size_t>(
                           cell_start_[static_cast<std::size_t>(row + x1 + 1)]);
            if (out.size() < used + (q1 - q0) + 1) out.resize(2 * (used + (q1 - q0)) + 64);
            std::uint64_t* dst = out.data();
            for (std::size_t q = q0; q < q1; ++q) {
                const Binned& o = binned_[q];
                const Real cut = ra + o.r + skin;
                const Real dx = xa.x() - o.x, dy = xa.y() - o.y, dz = xa.z() - o.z;
                dst[used] = (static_cast<std::uint64_t>(o.id) << 32) |
                            static_cast<std::uint32_t>(cell_items_[q]);
                used += static_cast<std::size_t>(o.id > ida) &
                        static_cast<std::size_t>(dx * dx + dy * dy + dz * dz < cut * cut);
            }
        }
    }
    return used;
}

namespace {
/// A ghost's candidates [first, used) of out, compacted to the owned partners (index < owned);
/// returns their count.
std::size_t owned_partners(std::vector<std::uint64_t>& out, std::size_t first, std::size_t used,
                           std::size_t owned) {
    std::size_t k = first;
    for (std::size_t u = first; u < used; ++u)
        if ((out[u] & 0xffffffffu) < owned) out[k++] = out[u];
    return k - first;
}
} // namespace

void ContactEngine::rebuild(const ParticleStore& P, const std::vector<Geometry*>& G, Real t,
                            ContactStore& pp, ContactStore& pw) {
    ++rebuilds;
    const std::size_t n = P.size();
    x_build_ = P.x;
    t_build_ = t;
    // ---- particle-particle: cell grid, cell size >= 2 Rmax + skin (any radius ratio)
    if (n > 1) {
        make_grid(P);
        // candidates per thread over contiguous ranges of a, concatenated in thread order: the
        // serial order (a ascending, then b by cell traversal, sorted within each a below)
        int T = par::max_threads();
        if (static_cast<int>(tl_.size()) < T) tl_.resize(static_cast<std::size_t>(T));
        run_count_.assign(static_cast<std::size_t>(T) + 1, 0);
#pragma omp parallel num_threads(T) if (n > par::kMinWork)
        {
            const int tn = par::team_size(), tid = par::thread_id();
#pragma omp single
            T = tn;
            auto [a0, a1] = par::chunk(n, tid, tn);
            // out: the partners of each a, then an end marker (kRunEnd << 32 | a); used is its
            // logical size (the buffer only grows, so a rebuild allocates nothing once warm)
            auto& out = tl_[static_cast<std::size_t>(tid)];
            std::size_t used = 0;
            for (std::size_t a = a0; a < a1; ++a) {
                const std::size_t first = used;
                used = partners(P, a, out, used);
                // partners in id order (a few per particle: insertion sort): each particle's
                // forces are then summed in an order that depends on the ids alone, not on
                // where the particles are stored
                if (a >= owned) used = first + owned_partners(out, first, used, owned);
                for (std::size_t u = first + 1; u < used; ++u)
                    for (std::size_t w = u; w > first && out[w] < out[w - 1]; --w)
                        std::swap(out[w], out[w - 1]);
                if (out.size() < used + 1) out.resize(2 * used + 64);
                out[used++] = (kRunEnd << 32) | a; // end marker of a's run
            }
            // each thread writes its candidates at the offset of the threads before it
            run_count_[static_cast<std::size_t>(tid) + 1] = used - (a1 - a0);
#pragma omp barrier
#pragma omp single
            {
                run_count_[0] = 0;
                for (int q = 0; q < T; ++q)
                    run_count_[static_cast<std::size_t>(q) + 1] +=
                        run_count_[static_cast<std::size_t>(q)];
                const std::size_t total = run_count_[static_cast<std::size_t>(T)];
                key_.resize(total);
                ki_.resize(total);
                kj_.resize(total);
            }
            std::size_t w = run_count_[static_cast<std::size_t>(tid)], run = 0;
            for (std::size_t k = 0; k < used; ++k) {
                if ((out[k] >> 32) != kRunEnd) continue;
                const auto ia = static_cast<Index>(out[k] & 0xffffffffu);
                for (std::size_t q = run; q < k; ++q, ++w) {
                    key_[w] = ContactStore::pair_key(ia, static_cast<std::int64_t>(out[q] >> 32));
                    ki_[w] = ia;
                    kj_[w] = static_cast<Index>(out[q] & 0xffffffffu);
                }
                run = k + 1;
            }
        }
    } else {
        key_.clear();
        ki_.clear();
        kj_.clear();
    }
    ke_.assign(key_.size(), -1);
    pp.replace(key_, ki_, kj_, ke_);
    index_pairs(P, pp);

    pp_batch.reserve(pp.size(), P.has_rotation());
    rebuild_walls(P, G, t, pw);
}

void ContactEngine::sort_wall_keys() {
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
}

void ContactEngine::rebuild_walls(const ParticleStore& P, const std::vector<Geometry*>& G, Real t,
                                  ContactStore& pw) {
    ++wall_rebuilds;
    const std::size_t n = std::min(P.size(), owned); // ghosts have no wall candidates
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
    // every element against the particles of contiguous chunks, one chunk per thread; lists per
    // (geometry, element) and thread, concatenated in (g, e, thread) order = (g, e, index) order
    std::vector<std::pair<std::size_t, int>> ge;
    for (std::size_t g = 0; g < G.size(); ++g)
        for (int e = 0; e < G[g]->elements(); ++e) ge.push_back({g, e});
    int T = par::max_threads();
    if (static_cast<int>(wl_.size()) < T) wl_.resize(static_cast<std::size_t>(T));
    if (static_cast<int>(wscratch_.size()) < T) wscratch_.resize(static_cast<std::size_t>(T));
    Real rmax = 0;
    for (Real r : P.radius) rmax = std::max(rmax, r);
#pragma omp parallel num_threads(T) if (n > par::kMinWork)
    {
        const int tn = par::team_size(), tid = par::thread_id();
#pragma omp single
        T = tn;
        const auto [a0, a1] = par::chunk(n, tid, tn);
        auto& lists = wl_[static_cast<std::size_t>(tid)];
        lists.resize(ge.size());
        auto& sc = wscratch_[static_cast<std::size_t>(tid)];
        for (std::size_t q = 0; q < ge.size(); ++q) {
            const auto [g, e] = ge[q];
            lists[q].clear();
            if (a1 <= a0) continue;
            Aabb box;
            if (use_bounds && G[g]->element_bounds(e, box)) {
                // only the particles within R_max + skin of the element's box
                const Vec3 m = Vec3::Constant(rmax + skin);
                const Vec3 lo = box.lo - m, hi = box.hi + m;
                sc.idx.clear();
                sc.x.clear();
                sc.r.clear();
                for (std::size_t a = a0; a < a1; ++a) {
                    const Vec3& x = P.x[a];
                    if (x.x() < lo.x() || x.y() < lo.y() || x.z() < lo.z() || x.x() > hi.x() ||
                        x.y() > hi.y() || x.z() > hi.z())
                        continue;
                    sc.idx.push_back(static_cast<Index>(a));
                    sc.x.push_back(x);
                    sc.r.push_back(P.radius[a]);
                }
                const std::size_t k = sc.idx.size();
                sc.e.assign(k, static_cast<Index>(e));
                sc.d.resize(k);
                sc.n.resize(k);
                sc.v.resize(k);
                if (k == 0) continue;
                SphereBatch sb{k, sc.x.data(), sc.r.data(), sc.e.data(), nullptr, skin};
                SurfaceHits hits{sc.d.data(), sc.n.data(), sc.v.data()};
                G[g]->query(sb, hits);
                for (std::size_t u = 0; u < k; ++u)
                    if (sc.d[u] < sc.r[u] + skin) lists[q].push_back(sc.idx[u]);
                continue;
            }
            std::fill(qe_.begin() + static_cast<std::ptrdiff_t>(a0),
                      qe_.begin() + static_cast<std::ptrdiff_t>(a1), static_cast<Index>(e));
            SphereBatch sb{a1 - a0,         P.x.data() + a0, P.radius.data() + a0,
                           qe_.data() + a0, nullptr,         skin};
            SurfaceHits hits{qd_.data() + a0, qn_.data() + a0, qv_.data() + a0};
            G[g]->query(sb, hits);
            for (std::size_t a = a0; a < a1; ++a)
                if (qd_[a] < P.radius[a] + skin) lists[q].push_back(static_cast<Index>(a));
        }
    }
    for (std::size_t q = 0; q < ge.size(); ++q) {
        const auto [g, e] = ge[q];
        for (int t = 0; t < T; ++t)
            for (Index a : wl_[static_cast<std::size_t>(t)][q]) {
                key_.push_back((static_cast<std::uint64_t>(g) << 56) |
                               (static_cast<std::uint64_t>(e) << 32) |
                               static_cast<std::uint64_t>(a));
                ki_.push_back(a);
                kj_.push_back(static_cast<Index>(g));
                ke_.push_back(static_cast<Index>(e));
            }
    }
    sort_wall_keys();
    pw.replace(key_, ki_, kj_, ke_);
    index_walls(P.size(), pw);
    pw_batch.reserve(pw.size(), P.has_rotation());
}

namespace {
/// Entries [k0, k1) of a batch as a batch of their own (history stays indexed by row).
ContactBatch sub_batch(ContactBatch s, std::size_t k0, std::size_t k1) {
    s.n = k1 - k0;
    s.i += k0;
    s.j += k0;
    s.row += k0;
    s.pair += k0;
    s.normal += k0;
    s.overlap += k0;
    s.rstar += k0;
    s.mstar += k0;
    s.vn += k0;
    s.vt += k0;
    if (s.wrel) s.wrel += k0;
    s.fn += k0;
    s.ft += k0;
    if (s.tr) s.tr += k0;
    return s;
}

/// Called by every thread of a parallel region with its count: returns where its entries start,
/// the counts summed in thread order (implicit barrier after the single).
std::size_t chunk_offset(std::vector<std::size_t>& cnt, int tid, int tn, std::size_t m) {
    cnt[static_cast<std::size_t>(tid) + 1] = m;
#pragma omp barrier
#pragma omp single
    for (int t = 0; t < tn; ++t)
        cnt[static_cast<std::size_t>(t) + 1] += cnt[static_cast<std::size_t>(t)];
    return cnt[static_cast<std::size_t>(tid)];
}

/// The start of each particle's run when the rows idx are grouped by particle index.
void csr_starts(const std::vector<Index>& idx, std::size_t np, std::vector<Index>& start) {
    start.assign(np + 1, 0);
    for (Index a : idx) ++start[static_cast<std::size_t>(a) + 1];
    for (std::size_t p = 0; p < np; ++p) start[p + 1] += start[p];
}

/// Counting sort of candidate rows by particle index (stable): start[p]..start[p+1] in list.
void csr_by(const std::vector<Index>& idx, std::size_t np, std::vector<Index>& start,
            std::vector<Index>& list, std::vector<Index>& fill) {
    csr_starts(idx, np, start);
    list.resize(idx.size());
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < idx.size(); ++c)
        list[static_cast<std::size_t>(fill[static_cast<std::size_t>(idx[c])]++)] =
            static_cast<Index>(c);
}
} // namespace

void ContactEngine::index_pairs(const ParticleStore& P, const ContactStore& pp) {
    // candidates are sorted by i: a range per particle; by j through a list, filled walking the
    // particles in id order, so that each particle's list holds its partners in id order (as its
    // range by i does): the sums over a particle's contacts follow the ids, not the storage order.
    // In parallel: the ranges by i from the sorted i; the list by j as a stable counting sort,
    // each thread counting and then filling the contacts of its chunk of the id order at offsets
    // after those of the threads before it (the serial fill's positions exactly)
    const std::size_t np = P.size(), nc = pp.j.size();
    P.id_order(by_id_, bucket_);
    istart_.resize(np + 1);
    jstart_.resize(np + 1);
    jlist_.resize(nc);
    int T = par::max_threads();
    if (static_cast<int>(jcount_.size()) < T) jcount_.resize(static_cast<std::size_t>(T));
    const Index* ci = pp.i.data();
    const Index* cj = pp.j.data();
#pragma omp parallel num_threads(T) if (nc > par::kMinWork)
    {
        const int tid = par::thread_id(), tn = par::team_size();
#pragma omp single
        T = tn;
        const auto [c0, c1] = par::chunk(nc, tid, tn);
        for (std::size_t c = c0; c < c1; ++c) // the particles whose range starts at c
            for (std::size_t p = c == 0 ? 0 : static_cast<std::size_t>(ci[c - 1]) + 1;
                 p <= static_cast<std::size_t>(ci[c]); ++p)
                istart_[p] = static_cast<Index>(c);
        if (tid == tn - 1)
            for (std::size_t p = nc == 0 ? 0 : static_cast<std::size_t>(ci[nc - 1]) + 1; p <= np;
                 ++p)
                istart_[p] = static_cast<Index>(nc);
#pragma omp barrier
        const auto [q0, q1] = par::chunk(np, tid, tn);
        auto& cnt = jcount_[static_cast<std::size_t>(tid)];
        cnt.assign(np, 0);
        for (std::size_t q = q0; q < q1; ++q) {
            const auto a = static_cast<std::size_t>(by_id_[q]);
            for (Index c = istart_[a]; c < istart_[a + 1]; ++c)
                ++cnt[static_cast<std::size_t>(cj[c])];
        }
#pragma omp barrier
#pragma omp single
        {
            jstart_[0] = 0;
            for (std::size_t p = 0; p < np; ++p) {
                Index run = jstart_[p];
                for (int t = 0; t < T; ++t) {
                    auto& ct = jcount_[static_cast<std::size_t>(t)];
                    const Index k = ct[p];
                    ct[p] = run; // thread t's first position in p's list
                    run += k;
                }
                jstart_[p + 1] = run;
            }
        }
        for (std::size_t q = q0; q < q1; ++q) {
            const auto a = static_cast<std::size_t>(by_id_[q]);
            for (Index c = istart_[a]; c < istart_[a + 1]; ++c)
                jlist_[static_cast<std::size_t>(cnt[static_cast<std::size_t>(cj[c])]++)] = c;
        }
    }
}

void ContactEngine::index_walls(std::size_t np, const ContactStore& pw) {
    csr_by(pw.i, np, wstart_, wlist_, csr_fill_);
}

void ContactEngine::save(StateWriter& w, bool force_rebuild) const {
    w.put("x_build", force_rebuild ? std::vector<Vec3>{} : x_build_);
    w.put("x_walls", force_rebuild ? std::vector<Vec3>{} : x_walls_);
    w.put_real("t_build", t_build_);
    w.put_real("t_walls", t_walls_);
    w.put_int("rebuilds", rebuilds);
    w.put_int("wall_rebuilds", wall_rebuilds);
}

void ContactEngine::load(const StateReader& r, const ParticleStore& P, std::size_t n_geometries,
                         const ContactStore& pp, const ContactStore& pw) {
    x_build_ = r.vec3s("x_build");
    x_walls_ = r.vec3s("x_walls");
    t_build_ = r.real("t_build");
    t_walls_ = r.real("t_walls");
    rebuilds = r.integer("rebuilds");
    wall_rebuilds = r.integer("wall_rebuilds");
    const std::size_t np = P.size();
    for (Index a : pp.i)
        if (a < 0 || static_cast<std::size_t>(a) >= np) r.fail("i", "particle index out of range");
    for (Index a : pw.i)
        if (a < 0 || static_cast<std::size_t>(a) >= np) r.fail("i", "particle index out of range");
    index_pairs(P, pp);
    index_walls(np, pw);
    pp_batch.reserve(pp.size(), P.has_rotation());
    pw_batch.reserve(pw.size(), P.has_rotation());
    pp_batch.n = pw_batch.n = 0;
    loads_.assign(n_geometries, WallLoads{});
    loads_valid_ = true;
}

namespace {
/// Depth of one contact-step into the family's counters (see OverlapStats).
inline void note_depth(Real ratio, Real l1, Real l2, std::int64_t& above1, std::int64_t& above2,
                       std::int64_t& sum) {
    above1 += ratio > l1;
    above2 += ratio > l2;
    sum += static_cast<std::int64_t>(ratio * ContactEngine::kDepthUnit);
}
/// Overlap bookkeeping of one touching contact: the largest ratio and its batch position w, the
/// touching flag set, and true the first time the contact is deeper than deep (bit 2 marks it).
inline bool note_overlap(Real ratio, Real deep, std::size_t w, Real& mx, std::int64_t& at,
                         std::uint8_t& touching) {
    if (ratio > mx) {
        mx = ratio;
        at = static_cast<std::int64_t>(w);
    }
    touching |= 1;
    if (ratio > deep && !(touching & 2)) {
        touching |= 2;
        return true;
    }
    return false;
}
} // namespace

void ContactEngine::kinematics(const ParticleStore& P, const std::vector<Geometry*>& G,
                               const std::vector<int>& geom_species, int n_species,
                               ContactStore& pp, ContactStore& pw,
                               const std::vector<ContactModel*>* fuse, Real dt,
                               const ContactModel* fused_pairs) {
    const int T = par::max_threads();
    tstats_.resize(static_cast<std::size_t>(T));
    for (auto& q : tstats_) {
        q.max_pp = q.max_pw = 0;
        q.at_pp = q.at_pw = -1;
        q.deep_pp = 0;
        q.deep_pw.assign(G.size(), 0);
        q.touching = q.above1 = q.above2 = q.depth_sum = {};
    }
    fused_ = fused_pairs != nullptr && P.has_rotation();
    pair_kinematics(P, n_species, pp, fuse, dt, fused_ ? fused_pairs : nullptr);
    wall_kinematics(P, G, geom_species, n_species, pw, fuse, dt);
    merge_stats(G.size());
}

void ContactEngine::merge_stats(std::size_t n_geometries) {
    ostats_.max_pp = ostats_.max_pw = 0;
    ostats_.at_pp = ostats_.at_pw = -1;
    ostats_.deep_pp = 0;
    ostats_.deep_pw.assign(n_geometries, 0);
    ostats_.touching = ostats_.above1 = ostats_.above2 = ostats_.depth_sum = {};
    for (const auto& q : tstats_) {
        // threads hold consecutive chunks in order: a strictly larger value wins, so a tie
        // keeps the first contact in candidate order whatever the thread count
        if (q.max_pp > ostats_.max_pp) {
            ostats_.max_pp = q.max_pp;
            ostats_.at_pp = q.at_pp;
        }
        if (q.max_pw > ostats_.max_pw) {
            ostats_.max_pw = q.max_pw;
            ostats_.at_pw = q.at_pw;
        }
        ostats_.deep_pp += q.deep_pp;
        for (std::size_t g = 0; g < n_geometries; ++g) ostats_.deep_pw[g] += q.deep_pw[g];
        for (std::size_t f = 0; f < 2; ++f) {
            ostats_.touching[f] += q.touching[f];
            ostats_.above1[f] += q.above1[f];
            ostats_.above2[f] += q.above2[f];
            ostats_.depth_sum[f] += q.depth_sum[f];
        }
    }
}

std::size_t ContactEngine::touching_pairs(const ParticleStore& P, ContactStore& pp, std::size_t c0,
                                          std::size_t c1, Index* touching) {
    // the touching candidates of this chunk, listed without branches
    const auto sentinel = static_cast<Index>(pp_batch.sentinel());
    std::size_t m = 0;
    for (std::size_t c = c0; c < c1; ++c) {
        const std::size_t a = static_cast<std::size_t>(pp.i[c]);
        const std::size_t b = static_cast<std::size_t>(pp.j[c]);
        const Real rs = P.radius[a] + P.radius[b];
        const Vec3 d = P.x[a] - P.x[b];
        const bool touch = d.x() * d.x() + d.y() * d.y() + d.z() * d.z() < rs * rs;
        if (!touch && pp.touching[c]) {
            pp.clear_history(c);
            pp.touching[c] = 0;
        }
        m_pp_[c] = sentinel; // until it is written: the zero row
        touching[m] = static_cast<Index>(c);
        m += touch;
    }
    return m;
}

/// The depth bookkeeping of one thread's pair contacts.
struct ContactEngine::DepthTally {
    Real mx = 0; // kept local: no shared cache line written per contact
    std::int64_t at = -1, n1 = 0, n2 = 0, dsum = 0, deep = 0;
    std::int64_t ghost = 0; // touching pairs whose first particle is a ghost (not counted here)
    /// One touching pair; a distributed run counts a pair on the process that owns its first
    /// particle only (mine), so that each is counted once (the largest depth takes every one).
    void note_pair(const ContactEngine& e, Real ratio, std::size_t w, std::uint8_t& touching,
                   bool mine) {
        if (note_overlap(ratio, e.deep_ratio, w, mx, at, touching) && mine) ++deep;
        if (mine)
            note_depth(ratio, e.deep_ratio, e.deep_ratio2, n1, n2, dsum);
        else
            ++ghost;
    }
    void into(OverlapStats& st, std::size_t f, std::size_t m) const {
        (f == 0 ? st.max_pp : st.max_pw) = mx;
        (f == 0 ? st.at_pp : st.at_pw) = at;
        if (f == 0) st.deep_pp = deep;
        st.touching[f] = static_cast<std::int64_t>(m) - ghost;
        st.above1[f] = n1;
        st.above2[f] = n2;
        st.depth_sum[f] = dsum;
    }
};

void ContactEngine::pair_kinematics(const ParticleStore& P, int n_species, ContactStore& pp,
                                    const std::vector<ContactModel*>* fuse, Real dt,
                                    const ContactModel* fm) {
    // pass 1 lists the overlapping candidates and ends contacts; pass 2 writes each overlapping
    // one at its position in candidate order (independent of the thread count)
    const bool rot = P.has_rotation();
    const int T = par::max_threads();
    cnt_.assign(static_cast<std::size_t>(T) + 1, 0);
    BatchData& B = pp_batch;
    const std::size_t nc = pp.size();
    touch_idx_.resize(std::max(touch_idx_.size(), nc));
    m_pp_.resize(nc);
    if (fm) B.reserve_fused(B.i.size());
    int used = 1;
#pragma omp parallel num_threads(T) if (nc > par::kMinWork)
    {
        const int tn = par::team_size(), tid = par::thread_id();
#pragma omp single
        used = tn;
        const auto [c0, c1] = par::chunk(nc, tid, tn);
        Index* touching = touch_idx_.data() + c0;
        const std::size_t m = touching_pairs(P, pp, c0, c1, touching);
        const std::size_t w0 = chunk_offset(cnt_, tid, tn, m);
        DepthTally tally;
        if (fm)
            fused_pairs(P, n_species, pp, dt, *fm, touching, m, w0, tally);
        else
            batch_pairs(P, n_species, pp, touching, m, w0, tally);
        tally.into(tstats_[static_cast<std::size_t>(tid)], 0, m);
        if (fuse && !fm) run_models(*fuse, B, false, dt, pp, rot, w0, w0 + m);
    }
    B.n = cnt_[static_cast<std::size_t>(used)];
}

void ContactEngine::batch_pairs(const ParticleStore& P, int n_species, ContactStore& pp,
                                const Index* touching, std::size_t m, std::size_t w,
                                DepthTally& tl) {
    const bool rot = P.has_rotation();
    BatchData& B = pp_batch;
    for (std::size_t t = 0; t < m; ++t, ++w) {
        const auto c = static_cast<std::size_t>(touching[t]);
        const std::size_t a = static_cast<std::size_t>(pp.i[c]);
        const std::size_t b = static_cast<std::size_t>(pp.j[c]);
        const lanes::V3<Real> wa = rot ? lanes::v3(P.omega[a]) : lanes::V3<Real>{};
        const lanes::V3<Real> wb = rot ? lanes::v3(P.omega[b]) : lanes::V3<Real>{};
        const lanes::PairKinematics<Real> q = lanes::pair_kinematics(
            lanes::Lane1{}, lanes::v3(P.x[a]), lanes::v3(P.x[b]), P.radius[a], P.radius[b],
            P.mass[a], P.mass[b], lanes::v3(P.v[a]), lanes::v3(P.v[b]), rot ? &wa : nullptr,
            rot ? &wb : nullptr);
        const Real ratio = q.delta / q.rstar;
        tl.note_pair(*this, ratio, w, pp.touching[c], a < owned);
        m_pp_[c] = static_cast<Index>(w);
        B.i[w] = static_cast<Index>(a);
        B.j[w] = static_cast<Index>(b);
        B.row[w] = static_cast<Index>(c);
        B.pair[w] = P.species[a] * n_species + P.species[b];
        B.normal[w] = lanes::vec3(q.n);
        B.overlap[w] = q.delta;
        B.rstar[w] = q.rstar;
        B.mstar[w] = q.mstar;
        B.vn[w] = q.vn;
        B.vt[w] = lanes::vec3(q.vt);
        B.fn[w] = 0;
        B.ft[w].setZero();
        if (rot) {
            B.wrel[w] = lanes::vec3(q.wrel);
            B.tr[w].setZero();
        }
    }
}

void ContactEngine::fused_pairs(const ParticleStore& P, int n_species, ContactStore& pp, Real dt,
                                const ContactModel& fm, const Index* touching, std::size_t m,
                                std::size_t w0, DepthTally& tl) {
    // tiles of the touching list: the indices written, the model's pass, the depths read while
    // the tile is in cache
    constexpr std::size_t kTile = 256;
    if (m == 0) return;
    BatchData& B = pp_batch;
    FusedPairs f;
    f.dt = dt;
    f.x = P.x.front().data();
    f.v = P.v.front().data();
    f.omega = P.omega.front().data();
    f.radius = P.radius.data();
    f.mass = P.mass.data();
    for (std::size_t h = 0; h < pp.specs().size(); ++h)
        f.history[h] = pp.history(static_cast<int>(h));
    for (std::size_t t0 = 0; t0 < m; t0 += kTile) {
        const std::size_t t1 = std::min(m, t0 + kTile), w = w0 + t0;
        for (std::size_t t = t0; t < t1; ++t) {
            const auto c = static_cast<std::size_t>(touching[t]);
            const std::size_t a = static_cast<std::size_t>(pp.i[c]);
            const std::size_t b = static_cast<std::size_t>(pp.j[c]);
            B.i[w0 + t] = static_cast<Index>(a);
            B.j[w0 + t] = static_cast<Index>(b);
            B.row[w0 + t] = static_cast<Index>(c);
            B.pair[w0 + t] = P.species[a] * n_species + P.species[b];
        }
        f.n = t1 - t0;
        f.i = B.i.data() + w;
        f.j = B.j.data() + w;
        f.row = B.row.data() + w;
        f.pair = B.pair.data() + w;
        f.overlap = B.overlap.data() + w;
        f.rstar = B.rstar.data() + w;
        f.force = B.fsum.data() + w;
        f.torque_i = B.ti.data() + w;
        f.torque_j = B.tj.data() + w;
        fm.compute_pairs(f);
        for (std::size_t t = t0; t < t1; ++t) {
            const auto c = static_cast<std::size_t>(touching[t]);
            const Real ratio = B.overlap[w0 + t] / B.rstar[w0 + t];
            tl.note_pair(*this, ratio, w0 + t, pp.touching[c],
                         static_cast<std::size_t>(B.i[w0 + t]) < owned);
            m_pp_[c] = static_cast<Index>(w0 + t);
        }
    }
}

void ContactEngine::group_by_geometry(const ContactStore& pw) {
    // the candidates' runs of one geometry each (they are grouped by geometry)
    const std::size_t nc = pw.size();
    groups_.clear();
    for (std::size_t c0 = 0; c0 < nc;) {
        std::size_t c1 = c0;
        while (c1 < nc && pw.j[c1] == pw.j[c0]) ++c1;
        groups_.push_back({c0, c1});
        c0 = c1;
    }
}

void ContactEngine::wall_kinematics(const ParticleStore& P, const std::vector<Geometry*>& G,
                                    const std::vector<int>& geom_species, int n_species,
                                    ContactStore& pw, const std::vector<ContactModel*>* fuse,
                                    Real dt) {
    const bool rot = P.has_rotation();
    const int T = par::max_threads();
    // ---- particle-geometry (candidates are grouped by geometry): queries in parallel chunks
    {
        BatchData& B = pw_batch;
        const std::size_t nc = pw.size();
        qx_.resize(nc);
        qr_.resize(nc);
        qe_.resize(std::max(qe_.size(), nc));
        qd_.resize(std::max(qd_.size(), nc));
        qn_.resize(std::max(qn_.size(), nc));
        qv_.resize(std::max(qv_.size(), nc));
        flag_.resize(std::max(flag_.size(), nc));
        m_pw_.resize(nc);
        group_by_geometry(pw);
        cnt_.assign(static_cast<std::size_t>(T) + 1, 0);
        wg_.resize(G.size());
        for (std::size_t g = 0; g < G.size(); ++g)
            wg_[g] = rot ? G[g]->angular_velocity() : Vec3::Zero();
        int used = 1;
#pragma omp parallel num_threads(T) if (nc > par::kMinWork / 4)
        {
            const int tn = par::team_size(), tid = par::thread_id();
#pragma omp single
            used = tn;
            const auto [c0, c1] = par::chunk(nc, tid, tn);
            for (std::size_t c = c0; c < c1; ++c) {
                qx_[c] = P.x[static_cast<std::size_t>(pw.i[c])];
                qr_[c] = P.radius[static_cast<std::size_t>(pw.i[c])];
                qe_[c] = pw.element[c];
            }
            // my chunk of every geometry group
            for (const auto& [g0, g1] : groups_) {
                const std::size_t lo = std::max(g0, c0), hi = std::min(g1, c1);
                if (lo >= hi) continue;
                SphereBatch sb{hi - lo,         qx_.data() + lo,         qr_.data() + lo,
                               qe_.data() + lo, pw.touching.data() + lo, 0};
                SurfaceHits hits{qd_.data() + lo, qn_.data() + lo, qv_.data() + lo};
                G[static_cast<std::size_t>(pw.j[lo])]->query(sb, hits);
            }
            std::size_t m = 0;
            for (std::size_t c = c0; c < c1; ++c) {
                const bool touch = P.radius[static_cast<std::size_t>(pw.i[c])] - qd_[c] > 0;
                if (!touch && pw.touching[c]) {
                    pw.clear_history(c);
                    pw.touching[c] = 0;
                }
                flag_[c] = touch;
                m += touch;
            }
            std::size_t w = chunk_offset(cnt_, tid, tn, m);
            OverlapStats& st = tstats_[static_cast<std::size_t>(tid)];
            DepthTally tl;
            for (std::size_t c = c0; c < c1; ++c) {
                if (!flag_[c]) {
                    m_pw_[c] = static_cast<Index>(B.sentinel());
                    continue;
                }
                const std::size_t a = static_cast<std::size_t>(pw.i[c]);
                const Index g = pw.j[c];
                const Real delta = P.radius[a] - qd_[c];
                const Real ratio = delta / P.radius[a];
                if (note_overlap(ratio, deep_ratio, w, tl.mx, tl.at, pw.touching[c]))
                    ++st.deep_pw[static_cast<std::size_t>(g)];
                note_depth(ratio, deep_ratio, deep_ratio2, tl.n1, tl.n2, tl.dsum);
                const Vec3 nrm = qn_[c];
                m_pw_[c] = static_cast<Index>(w);
                B.i[w] = static_cast<Index>(a);
                B.j[w] = g;
                B.row[w] = static_cast<Index>(c);
                B.pair[w] = P.species[a] * n_species + geom_species[static_cast<std::size_t>(g)];
                B.normal[w] = nrm;
                B.overlap[w] = delta;
                B.rstar[w] = P.radius[a];
                B.mstar[w] = P.mass[a];
                Vec3 vc = P.v[a] - qv_[c];
                if (rot) {
                    vc += P.omega[a].cross(-(P.radius[a] - 0.5 * delta) * nrm);
                    B.wrel[w] = P.omega[a] - wg_[static_cast<std::size_t>(g)];
                    B.tr[w].setZero();
                }
                split_velocity(B, w, vc, nrm);
                ++w;
            }
            tl.into(st, 1, m);
            if (fuse)
                run_models(*fuse, B, true, dt, pw, rot, cnt_[static_cast<std::size_t>(tid)], w);
        }
        B.n = cnt_[static_cast<std::size_t>(used)];
    }
}

void ContactEngine::run_models(const std::vector<ContactModel*>& models, BatchData& B, bool wall,
                               Real dt, ContactStore& store, bool rot, std::size_t k0,
                               std::size_t k1) {
    if (k1 <= k0) return;
    ContactBatch s = sub_batch(B.view(wall, dt, store, rot), k0, k1);
    for (ContactModel* cm : models) cm->compute(s);
}

void ContactEngine::compute_slots(const std::vector<ContactModel*>& models, ContactBatch& b) {
    // the batch split into contiguous sub-batches, one per thread; models are stateless per call
    const int T = par::max_threads();
#pragma omp parallel num_threads(T) if (b.n > par::kMinWork / 2)
    {
        const int tn = par::team_size(), tid = par::thread_id();
        const auto [k0, k1] = par::chunk(b.n, tid, tn);
        if (k1 > k0) {
            ContactBatch s = sub_batch(b, k0, k1);
            for (ContactModel* cm : models) cm->compute(s);
        }
    }
}

void ContactEngine::assemble(ParticleStore& P, const std::vector<Geometry*>& G) {
    const bool rot = P.has_rotation();
    const BatchData& A = pp_batch;
    const BatchData& W = pw_batch;
    const std::size_t np = P.size();
    const bool fused = fused_;
    // gather per particle in a fixed order: contacts as i, as j, then walls. The contacts as i
    // are one run of the batch per particle (the batch is in candidate order, sorted by i):
    // a sweep over the batch sums them, in the same order as a walk over the candidates would
    fi_.resize(np);
    if (rot) ti_.resize(np);
    pp_batch.zero_row(false, fused_);
    pw_batch.zero_row(true, false);
    if (fused_) {
        assemble_pairs(np);
    } else {
#pragma omp parallel if (np > par::kMinWork)
        {
            const auto [p0, p1] = par::chunk(np, par::thread_id(), par::team_size());
            std::size_t k = A.first_as_i(p0);
            for (std::size_t p = p0; p < p1; ++p) {
                Vec3 F = Vec3::Zero(), Tq = Vec3::Zero();
                const Real R = P.radius[p];
                for (; k < A.n && static_cast<std::size_t>(A.i[k]) == p; ++k) {
                    F += A.fn[k] * A.normal[k] + A.ft[k];
                    if (rot) Tq += -(R - 0.5 * A.overlap[k]) * A.normal[k].cross(A.ft[k]) + A.tr[k];
                }
                fi_[p] = F;
                if (rot) ti_[p] = Tq;
            }
        }
    }
#pragma omp parallel for schedule(static) if (np > par::kMinWork)
    for (std::ptrdiff_t pi = 0; pi < static_cast<std::ptrdiff_t>(np); ++pi) {
        const auto p = static_cast<std::size_t>(pi);
        Vec3 F = fi_[p], Tq = rot ? ti_[p] : Vec3::Zero();
        const Real R = P.radius[p];
        if (!istart_.empty() && p + 1 < istart_.size()) {
            for (Index q = jstart_[p]; q < jstart_[p + 1]; ++q) {
                // a contact that does not touch points at the batch's zero row
                const auto k = static_cast<std::size_t>(
                    m_pp_[static_cast<std::size_t>(jlist_[static_cast<std::size_t>(q)])]);
                if (fused) {
                    F -= A.fsum[k];
                    Tq += A.tj[k];
                    continue;
                }
                F -= A.fn[k] * A.normal[k] + A.ft[k];
                if (rot) Tq += -(R - 0.5 * A.overlap[k]) * A.normal[k].cross(A.ft[k]) - A.tr[k];
            }
        }
        if (!wstart_.empty() && p + 1 < wstart_.size())
            for (Index q = wstart_[p]; q < wstart_[p + 1]; ++q) {
                const auto k = static_cast<std::size_t>(
                    m_pw_[static_cast<std::size_t>(wlist_[static_cast<std::size_t>(q)])]);
                F += W.fn[k] * W.normal[k] + W.ft[k];
                if (rot) Tq += -(R - 0.5 * W.overlap[k]) * W.normal[k].cross(W.ft[k]) + W.tr[k];
            }
        P.f[p] += F;
        if (rot) P.torque[p] += Tq;
    }
    // the loads only for a geometry that takes them every step; else when an observer asks
    loads_valid_ = false;
    if (std::any_of(G.begin(), G.end(), [](const Geometry* g) { return g->wants_loads(); })) {
        sum_loads(P, G);
        for (std::size_t g = 0; g < G.size(); ++g)
            if (G[g]->wants_loads()) G[g]->accept_loads(loads_[g]);
    }
}

void ContactEngine::sum_loads(const ParticleStore& P, const std::vector<Geometry*>& G) {
    // loads on the geometries: exact sums of the contacts' shares, so that they do not depend
    // on the order of the contacts (storage order, threads, or a split over processes)
    const BatchData& W = pw_batch;
    const bool rot = P.has_rotation();
    load_sums_.resize(G.size());
    for (auto& L : load_sums_)
        for (auto& c : L) c.clear();
    for (std::size_t k = 0; k < W.n; ++k) {
        const std::size_t a = static_cast<std::size_t>(W.i[k]);
        const Vec3 F = W.fn[k] * W.normal[k] + W.ft[k];
        const Real lever = P.radius[a] - 0.5 * W.overlap[k];
        auto& L = load_sums_[static_cast<std::size_t>(W.j[k])];
        const Vec3 cpt = P.x[a] - lever * W.normal[k];
        Vec3 tq = cpt.cross(F);
        if (rot) tq += W.tr[k];
        for (int d = 0; d < 3; ++d) {
            L[static_cast<std::size_t>(d)].add(-F[d]);
            L[static_cast<std::size_t>(3 + d)].add(-tq[d]);
        }
    }
    loads_.assign(G.size(), WallLoads{});
    for (std::size_t g = 0; g < G.size(); ++g) {
        for (int d = 0; d < 3; ++d) {
            loads_[g].force[d] = load_sums_[g][static_cast<std::size_t>(d)].value();
            loads_[g].torque[d] = load_sums_[g][static_cast<std::size_t>(3 + d)].value();
        }
    }
    loads_valid_ = true;
}

void ContactEngine::assemble_pairs(std::size_t np) {
    // a fused model's per-contact sums, as i: the same order and the same additions as the batch
    // path's fn n + ft and its torque, so both give the same bits
    const BatchData& A = pp_batch;
#pragma omp parallel if (np > par::kMinWork)
    {
        const auto [p0, p1] = par::chunk(np, par::thread_id(), par::team_size());
        std::size_t k = A.first_as_i(p0);
        for (std::size_t p = p0; p < p1; ++p) {
            Vec3 F = Vec3::Zero(), Tq = Vec3::Zero();
            for (; k < A.n && static_cast<std::size_t>(A.i[k]) == p; ++k) {
                F += A.fsum[k];
                Tq += A.ti[k];
            }
            fi_[p] = F;
            ti_[p] = Tq;
        }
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
