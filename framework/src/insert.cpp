#include "insert.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace gmix {

namespace {

/// Hash grid of placed spheres for overlap tests during insertion.
class PlacedGrid {
public:
    explicit PlacedGrid(Real h) : h_(h) {}
    void add(const Vec3& x, Real r, std::size_t idx) {
        cells_[key(cell(x))].push_back({x, r, idx});
    }
    bool overlaps(const Vec3& x, Real r, Real rmax) const {
        const auto c = cell(x);
        const int reach = static_cast<int>(std::ceil((r + rmax) / h_));
        for (int dz = -reach; dz <= reach; ++dz)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx) {
                    auto it = cells_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
                    if (it == cells_.end()) continue;
                    for (const auto& s : it->second) {
                        const Real rs = r + s.r;
                        if ((s.x - x).squaredNorm() < rs * rs) return true;
                    }
                }
        return false;
    }

private:
    struct S {
        Vec3 x;
        Real r;
        std::size_t idx;
    };
    std::array<std::int64_t, 3> cell(const Vec3& x) const {
        return {static_cast<std::int64_t>(std::floor(x[0] / h_)),
                static_cast<std::int64_t>(std::floor(x[1] / h_)),
                static_cast<std::int64_t>(std::floor(x[2] / h_))};
    }
    static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
        const std::uint64_t m = (1u << 21) - 1;
        return ((static_cast<std::uint64_t>(c[0]) & m) << 42) |
               ((static_cast<std::uint64_t>(c[1]) & m) << 21) |
               (static_cast<std::uint64_t>(c[2]) & m);
    }
    Real h_;
    std::unordered_map<std::uint64_t, std::vector<S>> cells_;
};

bool hits_geometry(const std::vector<Geometry*>& geoms, const Vec3& x, Real r) {
    for (const Geometry* g : geoms) {
        for (int e = 0; e < g->elements(); ++e) {
            Real d = 0;
            Vec3 n, v;
            Index el = e;
            SphereBatch sb{1, &x, &r, &el};
            SurfaceHits h{&d, &n, &v};
            g->query(sb, h);
            if (d < r) return true;
        }
    }
    return false;
}

} // namespace

void place_particles(std::vector<Params>& groups, const std::vector<Species>& species,
                     const std::vector<Geometry*>& geoms, ParticleStore& P, std::mt19937_64& rng) {
    struct Group {
        Params p;
        int species;
        std::int64_t count;
        std::vector<Real> radii;
        std::string placement;
        Vec3 lo, hi, vel;
        Real spread = 0;
        std::vector<Vec3> positions, velocities;
        std::int64_t attempts;
        Real spacing;
    };
    std::vector<Group> gs;
    Real rmax_all = 0;
    for (auto& p : groups) {
        p.set_component("particles");
        Group g{};
        g.p = p;
        const std::string sp = p.get<std::string>("species", any(), "species name (from species:)");
        g.species = -1;
        std::vector<std::string> names;
        for (std::size_t s = 0; s < species.size(); ++s) {
            names.push_back(species[s].name);
            if (species[s].name == sp) g.species = static_cast<int>(s);
        }
        if (g.species < 0) {
            const std::string n = nearest(sp, names);
            std::string all;
            for (const auto& s : names) all += (all.empty() ? "" : ", ") + s;
            p.fail_key("species",
                       fmt::format("unknown species '{}'{}; defined: {}", sp,
                                   n.empty() ? "" : fmt::format(" (did you mean '{}'?)", n),
                                   all.empty() ? "(none: add a species: list)" : all));
        }
        g.placement = p.choice("placement", "random", {"random", "lattice", "explicit"},
                               "random non-overlapping fill, a simple cubic lattice, or explicit "
                               "positions");
        if (g.placement == "explicit") {
            g.positions =
                p.get<std::vector<Vec3>>("positions", any(), "centres (m), one per particle");
            g.velocities = p.get<std::vector<Vec3>>(
                "velocities", {}, any(), "velocities (m/s), one per particle (default 0)");
            if (!p.describing() && g.positions.empty())
                p.fail_key("positions", "needs at least one position");
            if (!g.velocities.empty() && g.velocities.size() != g.positions.size())
                p.fail_key("velocities", fmt::format("has {} entries for {} positions",
                                                     g.velocities.size(), g.positions.size()));
            g.count = static_cast<std::int64_t>(g.positions.size());
            p.consume("count");
        } else {
            g.count = p.get<std::int64_t>("count", gt(0), "number of particles");
        }
        // radius: a number (fixed) or {uniform: [r_min, r_max]}
        Params rp = p.child("radius", "m: a number, or {uniform: [r_min, r_max]}");
        if (!p.has("radius"))
            p.fail("missing required key 'radius' (m: a number or {uniform: [min, max]})");
        if (rp.is_scalar()) {
            const Real r = p.get<Real>("radius", gt(0), "radius (m)");
            g.radii.assign(static_cast<std::size_t>(g.count), r);
        } else {
            const std::vector<Real> u = rp.get<std::vector<Real>>(
                "uniform", gt(0), "[r_min, r_max] (m), uniform in radius");
            if (u.size() != 2 || u[0] > u[1])
                rp.fail_key("uniform", "expected [r_min, r_max] with 0 < r_min <= r_max (m)");
            std::uniform_real_distribution<Real> dist(u[0], u[1]);
            for (std::int64_t k = 0; k < g.count; ++k) g.radii.push_back(dist(rng));
        }
        if (g.placement != "explicit") {
            Params reg = p.child("region", "box to fill (random, lattice)");
            g.lo = reg.get<Vec3>("min", any(), "lower corner (m)");
            g.hi = reg.get<Vec3>("max", any(), "upper corner (m)");
            if (!((g.hi - g.lo).array() > 0).all())
                reg.fail("region.max must exceed region.min in x, y and z");
        }
        g.vel = p.get<Vec3>("velocity", Vec3::Zero(), any(), "initial velocity (m/s)");
        g.spread = p.get<Real>("velocity_spread", 0.0, ge(0),
                               "adds a uniform random velocity in [-a, a] to each component (m/s)");
        g.attempts = p.get<std::int64_t>("max_attempts", 2000, gt(0),
                                         "random placement: tries per particle before giving up");
        g.spacing =
            p.get<Real>("spacing", 0.0, ge(0), "lattice spacing (m); 0: 2.02 x the largest radius");
        for (Real r : g.radii) rmax_all = std::max(rmax_all, r);
        gs.push_back(std::move(g));
    }
    for (const auto& s : P.radius) rmax_all = std::max(rmax_all, s);
    if (gs.empty()) return;

    PlacedGrid grid(2 * rmax_all);
    for (std::size_t k = 0; k < P.size(); ++k) grid.add(P.x[k], P.radius[k], k);

    for (auto& g : gs) {
        const Real rho = species[static_cast<std::size_t>(g.species)].density;
        std::vector<Real> radii = g.radii;
        if (g.placement != "explicit") std::sort(radii.begin(), radii.end(), std::greater<>());
        std::vector<Vec3> pos;
        if (g.placement == "explicit") {
            // given as is: overlapping states are the user's choice (e.g. test fixtures)
            pos = g.positions;
        } else if (g.placement == "lattice") {
            const Real a = g.spacing > 0 ? g.spacing : 2.02 * radii.front();
            const Real r0 = radii.front();
            std::array<std::int64_t, 3> nd{};
            for (int k = 0; k < 3; ++k)
                nd[k] = std::max<std::int64_t>(
                    0, static_cast<std::int64_t>(std::floor((g.hi[k] - g.lo[k] - 2 * r0) / a)) + 1);
            if (g.hi[0] - g.lo[0] < 2 * r0 || g.hi[1] - g.lo[1] < 2 * r0 ||
                g.hi[2] - g.lo[2] < 2 * r0)
                nd = {0, 0, 0};
            // fill bottom-up along y, then x, then z
            for (std::int64_t y = 0; y < nd[1] && static_cast<std::int64_t>(pos.size()) < g.count;
                 ++y)
                for (std::int64_t z = 0;
                     z < nd[2] && static_cast<std::int64_t>(pos.size()) < g.count; ++z)
                    for (std::int64_t x = 0;
                         x < nd[0] && static_cast<std::int64_t>(pos.size()) < g.count; ++x) {
                        const Vec3 c = g.lo + Vec3(r0 + a * static_cast<Real>(x),
                                                   r0 + a * static_cast<Real>(y),
                                                   r0 + a * static_cast<Real>(z));
                        const Real r = radii[pos.size()];
                        if (grid.overlaps(c, r, rmax_all) || hits_geometry(geoms, c, r)) continue;
                        grid.add(c, r, P.size() + pos.size());
                        pos.push_back(c);
                    }
            if (static_cast<std::int64_t>(pos.size()) < g.count)
                g.p.fail(
                    fmt::format("cannot place {} particles on a lattice of spacing {} m in the "
                                "region: only {} fit ({} x {} x {} sites, less those blocked "
                                "by walls or particles); enlarge the region or lower count",
                                g.count, a, pos.size(), nd[0], nd[1], nd[2]));
        } else {
            for (std::size_t k = 0; k < radii.size(); ++k) {
                const Real r = radii[k];
                std::uniform_real_distribution<Real> ux(g.lo[0] + r, g.hi[0] - r);
                std::uniform_real_distribution<Real> uy(g.lo[1] + r, g.hi[1] - r);
                std::uniform_real_distribution<Real> uz(g.lo[2] + r, g.hi[2] - r);
                bool ok = false;
                if ((g.hi - g.lo).minCoeff() > 2 * r) {
                    for (std::int64_t t = 0; t < g.attempts && !ok; ++t) {
                        const Vec3 c(ux(rng), uy(rng), uz(rng));
                        if (grid.overlaps(c, r, rmax_all) || hits_geometry(geoms, c, r)) continue;
                        grid.add(c, r, P.size() + pos.size());
                        pos.push_back(c);
                        ok = true;
                    }
                }
                if (!ok)
                    g.p.fail(fmt::format("cannot place {} non-overlapping particles in the region: "
                                         "only {} fit after {} random tries for the next one; "
                                         "enlarge the region, lower count, or use placement: "
                                         "lattice",
                                         g.count, pos.size(), g.attempts));
            }
        }
        const std::size_t base = P.size();
        P.resize(base + pos.size());
        for (std::size_t k = 0; k < pos.size(); ++k) {
            const std::size_t q = base + k;
            P.id[q] = static_cast<std::int64_t>(q);
            P.x[q] = pos[k];
            P.v[q] = g.velocities.empty() ? g.vel : g.velocities[k];
            if (g.spread > 0) {
                std::uniform_real_distribution<Real> us(-g.spread, g.spread);
                P.v[q] += Vec3(us(rng), us(rng), us(rng));
            }
            P.radius[q] = radii[k];
            P.mass[q] = 4.0 / 3.0 * std::numbers::pi * rho * std::pow(radii[k], 3);
            P.inv_mass[q] = 1.0 / P.mass[q];
            P.species[q] = g.species;
        }
    }
}

} // namespace gmix
