#include "placement.hpp"

#include "data_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <unordered_map>

namespace gmix {

namespace {

constexpr Real kSphere = 4.0 / 3.0 * std::numbers::pi;

/// Hash grid of placed spheres for overlap tests during placement.
class PlacedGrid {
public:
    explicit PlacedGrid(Real h) : h_(h) {}
    void add(const Vec3& x, Real r) { cells_[key(cell(x))].push_back({x, r}); }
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

/// Uniform centres in the region (above floor_y, at most max_drop above it, inside the
/// cylinder if one is given).
struct Sampler {
    Vec3 lo, hi;
    Real cyl_radius, max_drop;
    std::mt19937_64& rng;
    Real floor_y;
    bool draw(Real r, Vec3& c) {
        const Real ylo = std::max(lo[1], floor_y);
        const Real yhi = max_drop > 0 ? std::min(hi[1], ylo + max_drop) : hi[1];
        if (hi[0] - lo[0] <= 2 * r || yhi - ylo <= 2 * r || hi[2] - lo[2] <= 2 * r) return false;
        std::uniform_real_distribution<Real> ux(lo[0] + r, hi[0] - r), uy(ylo + r, yhi - r),
            uz(lo[2] + r, hi[2] - r);
        c = Vec3(ux(rng), uy(rng), uz(rng));
        if (cyl_radius > 0 && std::hypot(c.x(), c.y()) > cyl_radius - r) return false;
        return true;
    }
};

/// A grid of the particles already in the store.
PlacedGrid grid_of(const ParticleStore& P, Real rmax) {
    PlacedGrid grid(2 * std::max<Real>(rmax, 1e-12));
    for (std::size_t k = 0; k < P.size(); ++k) grid.add(P.x[k], P.radius[k]);
    return grid;
}

} // namespace

Real cylinder_fill_level(Real f, Real R) {
    f = std::clamp<Real>(f, 0, 1);
    Real lo = 0, hi = 2 * std::numbers::pi;
    for (int k = 0; k < 100; ++k) {
        const Real mid = 0.5 * (lo + hi);
        if ((mid - std::sin(mid)) / (2 * std::numbers::pi) < f)
            lo = mid;
        else
            hi = mid;
    }
    return -R * std::cos(0.25 * (lo + hi));
}

PlacementSource::PlacementSource(Params& p, std::string placement)
    : placement_(std::move(placement)) {
    p.set_component("particles"); // messages name the list entry, as for every particle group
    p_ = p;
    parse_amount(p);
    if (placement_ != "file") parse_radius(p); // a data file gives each particle's diameter
    parse_region_and_velocity(p);
    parse_insert(p);
}

/// How many: explicit positions, a data file, or one of count, mass and solid_volume.
void PlacementSource::parse_amount(Params& p) {
    if (placement_ == "explicit") {
        positions_ = p.get<std::vector<Vec3>>("positions", any(), "centres (m), one per particle");
        velocities_ =
            p.get<std::vector<Vec3>>("velocities", {}, in_range(-kMaxDataSpeed, kMaxDataSpeed),
                                     "velocities (m/s), one per particle (default 0)");
        if (!p.describing() && positions_.empty())
            p.fail_key("positions", "needs at least one position");
        if (!velocities_.empty() && velocities_.size() != positions_.size())
            p.fail_key("velocities", fmt::format("has {} entries for {} positions",
                                                 velocities_.size(), positions_.size()));
        count_ = static_cast<std::int64_t>(positions_.size());
        amount_ = "positions";
        p.consume("count");
    } else if (placement_ == "file") {
        const std::string f = p.get<std::string>(
            "file", any(),
            "LAMMPS atom_style sphere data file (id type diameter density x y z ...; "
            "Velocities: id vx vy vz wx wy wz), relative to the config file");
        std::filesystem::path fp(f);
        if (fp.is_relative() && p.file().find('<') == std::string::npos)
            fp = std::filesystem::path(p.file()).parent_path() / fp;
        file_ = fp.string();
        atom_type_ = static_cast<int>(p.get<std::int64_t>(
            "atom_type", 0, in_range(0, 1e9),
            "read only the atoms of this type (0: the file must hold a single type)"));
        amount_ = "the data file";
        p.consume("count");
    } else {
        count_ = p.maybe<std::int64_t>("count", gt(0), "number of particles");
        mass_ = p.maybe<Real>("mass", gt(0), "total particle mass (kg), instead of count");
        solid_volume_ =
            p.maybe<Real>("solid_volume", gt(0), "total solid volume (m^3), instead of count");
        if (!p.describing() &&
            (count_.has_value() + mass_.has_value() + solid_volume_.has_value()) != 1)
            p.fail("give exactly one of count, mass (kg) or solid_volume (m^3)");
        if (mass_) amount_ = fmt::format("mass {:.4g} kg", *mass_);
        if (solid_volume_) amount_ = fmt::format("solid_volume {:.4g} m^3", *solid_volume_);
    }
}

/// radius: a number, {uniform: [r_min, r_max]}, {psd: {...}} or {classes: {...}}.
void PlacementSource::parse_radius(Params& p) {
    if (!p.has("radius") && !p.describing())
        p.fail("missing required key 'radius' (m: a number, {uniform: [min, max]}, {psd: ...} "
               "or {classes: ...})");
    Params rp =
        p.child("radius", "m: a number, {uniform: [r_min, r_max]}, {psd: {...}}, {classes: {...}}");
    const bool all = p.describing(); // describe: every form's keys
    if (!all && rp.has("uniform") + rp.has("psd") + rp.has("classes") > 1)
        rp.fail("radius: give one of uniform, psd or classes");
    if (rp.is_scalar() && !all) {
        size_ = Size::fixed;
        r_fixed_ = p.get<Real>("radius", gt(0), "radius (m)");
        r_min_bound_ = r_fixed_;
    }
    if (all || rp.has("uniform")) {
        size_ = Size::uniform;
        const std::vector<Real> u =
            rp.get<std::vector<Real>>("uniform", gt(0), "[r_min, r_max] (m), uniform in radius");
        if (!all && (u.size() != 2 || u[0] > u[1]))
            rp.fail_key("uniform", "expected [r_min, r_max] with 0 < r_min <= r_max (m)");
        if (u.size() == 2) {
            u_lo_ = u[0];
            u_hi_ = u[1];
            r_min_bound_ = u_lo_;
        }
    }
    if (all || rp.has("psd")) {
        size_ = Size::distribution;
        Params q = rp.child("psd", "cumulative volume table");
        const auto d = q.get<std::vector<Real>>("d", gt(0), "diameters (m), ascending");
        const auto q3 =
            q.get<std::vector<Real>>("Q3", in_range(0, 1), "cumulative volume fractions");
        const Real s = q.get<Real>("size_scale", 1.0, gt(0), "factor on every diameter");
        const std::string lt = q.choice("lower_tail", "linear", {"linear", "clip"},
                                        "below d_1: linear to 2 d_1 - d_2, or none");
        const std::string ut =
            q.choice("upper_tail", "point_mass", {"point_mass", "linear"},
                     "above d_n: a point mass at d_n, or linear to 2 d_n - d_(n-1)");
        const std::string cv = q.choice("conversion", "exact", {"exact", "mercury_approx"},
                                        "volume -> number conversion");
        if (!q.describing()) try {
                psd_ = Psd::from_table(d, q3, s, lt, ut, cv);
            } catch (const ConfigError& e) {
                q.fail(e.what());
            }
    }
    if (all || rp.has("classes")) {
        size_ = Size::distribution;
        Params q = rp.child("classes", "discrete diameters");
        const auto d = q.get<std::vector<Real>>("diameter", gt(0), "class diameters (m)");
        const auto v =
            q.get<std::vector<Real>>("volume_fraction", ge(0), "volume fraction of each class");
        const Real s = q.get<Real>("size_scale", 1.0, gt(0), "factor on every diameter");
        if (!q.describing()) try {
                psd_ = Psd::from_classes(d, v, s);
            } catch (const ConfigError& e) {
                q.fail(e.what());
            }
    }
    if (!all && !rp.is_scalar() && !rp.has("uniform") && !rp.has("psd") && !rp.has("classes")) {
        rp.fail("radius: give a number (m), {uniform: [r_min, r_max]}, {psd: {d, Q3, ...}} or "
                "{classes: {diameter, volume_fraction}}");
    }
    if (psd_) r_min_bound_ = 0.5 * psd_->d_min();
    if (size_ == Size::uniform && !count_ && !p.describing())
        p.fail("mass or solid_volume needs a size distribution; with a fixed radius give "
               "count");
}

/// The region to fill (random, lattice), the initial velocities and the placement's tries.
void PlacementSource::parse_region_and_velocity(Params& p) {
    if (placement_ != "explicit" && placement_ != "file") {
        Params reg = p.child("region", "box to fill (random, lattice)");
        lo_ = reg.get<Vec3>("min", any(), "lower corner (m)");
        hi_ = reg.get<Vec3>("max", any(), "upper corner (m)");
        cyl_radius_ = reg.maybe<Real>("cylinder_radius", gt(0),
                                      "also inside this cylinder about the z axis (m); leave "
                                      "it out for the whole box")
                          .value_or(0.0);
        if (!p.describing() && !((hi_ - lo_).array() > 0).all())
            reg.fail("region.max must exceed region.min in x, y and z");
    }
    vel_ = p.get<Vec3>("velocity", Vec3::Zero(), in_range(-kMaxDataSpeed, kMaxDataSpeed),
                       "initial velocity (m/s)");
    spread_ = p.get<Real>("velocity_spread", 0.0, in_range(0, kMaxDataSpeed),
                          "adds a uniform random velocity in [-a, a] to each component (m/s)");
    attempts_ = p.get<std::int64_t>("max_attempts", 2000, gt(0),
                                    "random placement: tries per particle before giving up");
    spacing_ =
        p.get<Real>("spacing", 0.0, ge(0), "lattice spacing (m); 0: 2.02 x the largest radius");
}

/// insert: batches during the run (placement: random).
void PlacementSource::parse_insert(Params& p) {
    if (p.has("insert") || (p.describing() && placement_ == "random")) {
        Params q = p.child("insert", "insert during the run, in batches (placement: random)");
        dynamic_ = !p.describing();
        if (dynamic_ && placement_ != "random") q.fail("insert: needs placement: random");
        start_ = q.get<Real>("start", 0.0, ge(0), "time of the first batch (s)");
        interval_ = q.get<Real>("interval", 0.01, gt(0), "time between batches (s)");
        duration_ = q.get<Real>("duration", 0.0, ge(0),
                                "spread the list over this time (s); 0: as many as fit per batch");
        per_event_ = static_cast<std::size_t>(
            q.get<std::int64_t>("per_batch", 0, ge(0), "particles per batch; 0: from duration"));
        wall_margin_ =
            q.get<Real>("wall_margin", 0.0, ge(0), "extra clearance from every wall (m)");
        fill_floor_ = q.get<bool>("fill_floor", false, any(),
                                  "raise the region floor with the flat fill level of a "
                                  "horizontal cylinder (docs/hsbr.md)");
        fill_phi_ = q.get<Real>("fill_solid_fraction", 0.55, in_range_open_lo(0, 1),
                                "solid fraction of the settled bulk for the fill level");
        fill_radius_ =
            q.get<Real>("fill_radius", 0.0, ge(0), "cylinder radius for the fill level (m)");
        fill_length_ =
            q.get<Real>("fill_length", 0.0, ge(0), "cylinder length for the fill level (m)");
        max_drop_ = q.get<Real>(
            "max_drop_height", 0.0, ge(0),
            "> 0: insert at most this high above the floor (m), limiting impact speeds");
        if (fill_floor_ && (fill_radius_ <= 0 || fill_length_ <= 0))
            q.fail("fill_floor needs fill_radius and fill_length (m)");
        next_time_ = start_;
    }
}

void PlacementSource::plan(const SourceContext& ctx) {
    species_ = ctx.species;
    species_name_ = ctx.species_name;
    rho_ = ctx.density;
    if (placement_ == "file") {
        try {
            DataFileAtoms a = read_data_file(file_, rho_, atom_type_);
            file_ids_ = std::move(a.ids);
            file_lines_ = std::move(a.lines);
            positions_ = std::move(a.positions);
            velocities_ = std::move(a.velocities);
            omegas_ = std::move(a.omegas);
            radii_ = std::move(a.radii);
        } catch (const ConfigError& e) {
            p_.fail_key("file", e.what());
        }
        count_ = static_cast<std::int64_t>(positions_.size());
        ctx.reserve(p_, static_cast<double>(*count_), amount_);
        r_min_bound_ = radii_.empty() ? 0 : *std::min_element(radii_.begin(), radii_.end());
    } else {
        plan_sizes(ctx);
    }
    plan_insertion();
}

void PlacementSource::plan_sizes(const SourceContext& ctx) {
    std::optional<Real> volume;
    if (mass_) volume = *mass_ / rho_;
    if (solid_volume_) volume = *solid_volume_;
    if (size_ == Size::fixed) {
        const double n =
            count_
                ? static_cast<double>(*count_)
                : std::max(1.0, std::round(*volume / (kSphere * r_fixed_ * r_fixed_ * r_fixed_)));
        ctx.reserve(p_, n, amount_);
        radii_.assign(static_cast<std::size_t>(n), r_fixed_);
    } else if (size_ == Size::uniform) {
        const auto n = static_cast<std::size_t>(*count_);
        ctx.reserve(p_, static_cast<double>(n), amount_);
        std::uniform_real_distribution<Real> dist(u_lo_, u_hi_);
        for (std::size_t k = 0; k < n; ++k) radii_.push_back(dist(*ctx.rng));
    } else {
        ctx.reserve(p_, count_ ? static_cast<double>(*count_) : *volume / psd_->mean_volume(),
                    amount_);
        const std::vector<Real> dia =
            count_ ? psd_->sample(static_cast<std::size_t>(*count_), *ctx.rng)
                   : psd_->sample_volume(*volume, *ctx.rng);
        for (Real x : dia) radii_.push_back(0.5 * x);
    }
    // the same floor as for data files: below 0.1 um, contact forces other than the ones gmix
    // models dominate, and the time step would be absurdly small
    if (r_min_bound_ < 0.5e-7)
        p_.fail_key("radius", fmt::format("the smallest diameter is {:.3g} m; gmix models "
                                          "particles of at least 1e-7 m",
                                          2 * r_min_bound_));
}

void PlacementSource::plan_insertion() {
    if (dynamic_) {
        if (per_event_ == 0) {
            const Real events =
                duration_ > 0 ? std::max<Real>(1, std::floor(duration_ / interval_)) : 1;
            per_event_ =
                static_cast<std::size_t>(std::ceil(static_cast<Real>(radii_.size()) / events));
        }
    } else if (placement_ != "explicit" && placement_ != "file") {
        std::sort(radii_.begin(), radii_.end(), std::greater<>()); // largest first fills best
    }
}

Real PlacementSource::min_radius() const {
    Real lo = r_min_bound_;
    for (Real r : radii_) lo = std::min(lo, r);
    return lo;
}

void PlacementSource::append(ParticleStore& P, const Vec3& x, const Vec3& v, Real r,
                             Real mass) const {
    const std::size_t q = P.size();
    P.resize(q + 1);
    P.id[q] = static_cast<std::int64_t>(q);
    P.x[q] = x;
    P.v[q] = v;
    P.radius[q] = r;
    P.mass[q] = mass;
    P.inv_mass[q] = 1.0 / P.mass[q];
    P.species[q] = species_;
}

namespace {
/// Given positions (a data file, explicit) must have their centres in front of every wall
/// element and overlap no wall by more than abort_overlap R: a particle outside the vessel or
/// deep in a wall would be shot out at the first step.
void check_given_positions(const Params& p, const std::vector<Vec3>& x,
                           const std::vector<Real>& radii, const std::vector<std::int64_t>& ids,
                           const std::vector<Geometry*>& geoms, Real abort_overlap) {
    const std::size_t n = x.size();
    std::vector<Index> el(n);
    std::vector<Real> d(n);
    std::vector<Vec3> nrm(n), vel(n);
    for (const Geometry* geo : geoms)
        for (int e = 0; e < geo->elements(); ++e) {
            std::fill(el.begin(), el.end(), static_cast<Index>(e));
            SphereBatch b;
            b.n = n;
            b.x = x.data();
            b.radius = radii.data();
            b.element = el.data();
            SurfaceHits h{d.data(), nrm.data(), vel.data()};
            if (n) geo->query(b, h);
            for (std::size_t k = 0; k < n; ++k) {
                const Real r = radii[k], overlap = r - d[k];
                if (d[k] >= 0 && overlap <= abort_overlap * r) continue;
                const Vec3& c = x[k];
                const std::string who =
                    ids.empty() ? fmt::format("position {}", k) : fmt::format("atom id {}", ids[k]);
                p.fail(d[k] < 0 ? fmt::format("{} at ({:.4g}, {:.4g}, {:.4g}) m lies behind a "
                                              "wall ({}) by {:.3g} m, outside the space the "
                                              "walls enclose; move it or fix the geometry",
                                              who, c.x(), c.y(), c.z(), geo->element_name(e), -d[k])
                                : fmt::format("{} at ({:.4g}, {:.4g}, {:.4g}) m overlaps a wall "
                                              "({}) by {:.3g} R, more than checks.abort_overlap "
                                              "= {}; move it or fix the geometry",
                                              who, c.x(), c.y(), c.z(), geo->element_name(e),
                                              overlap / r, abort_overlap));
            }
        }
}
/// Given positions must not overlap each other by more than abort_overlap R* (two atoms at one
/// position would explode at the first step): a cell search over pairs.
void check_given_pairs(const Params& p, const std::vector<Vec3>& x, const std::vector<Real>& radii,
                       const std::vector<std::int64_t>& ids, const std::vector<std::size_t>& lines,
                       Real abort_overlap) {
    const std::size_t n = x.size();
    if (n < 2) return;
    const Real rmax = *std::max_element(radii.begin(), radii.end());
    const Real h = 2 * rmax;
    auto cell = [&](const Vec3& c, int dx, int dy, int dz) {
        const auto q = [&](Real v, int o) {
            return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / h)) + o +
                                              (1 << 20)) &
                   0x1fffff;
        };
        return (q(c.x(), dx) << 42) | (q(c.y(), dy) << 21) | q(c.z(), dz);
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
    for (std::size_t a = 0; a < n; ++a) cells[cell(x[a], 0, 0, 0)].push_back(a);
    auto who = [&](std::size_t a) {
        return ids.empty()
                   ? fmt::format("position {}", a)
                   : fmt::format("atom id {} (line {})", ids[a], a < lines.size() ? lines[a] : 0);
    };
    for (std::size_t a = 0; a < n; ++a)
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto it = cells.find(cell(x[a], dx, dy, dz));
                    if (it == cells.end()) continue;
                    for (std::size_t b : it->second) {
                        if (b <= a) continue;
                        const Real rs = radii[a] + radii[b], dist = (x[a] - x[b]).norm();
                        const Real ratio = (rs - dist) / (radii[a] * radii[b] / rs);
                        if (ratio <= abort_overlap) continue;
                        p.fail(fmt::format("{} and {} overlap by {:.3g} R* (centres {:.3g} m "
                                           "apart, radii {:.4g} and {:.4g} m), more than "
                                           "checks.abort_overlap = {}: they would be thrown "
                                           "apart at the first step; remove one or move them",
                                           who(a), who(b), ratio, dist, radii[a], radii[b],
                                           abort_overlap));
                    }
                }
}
} // namespace

void PlacementSource::place_initial(ParticleStore& P, const SourceContext& ctx) {
    if (dynamic_) return;
    const std::vector<Geometry*>& geoms = *ctx.geometries;
    Real rmax = 0;
    for (Real r : radii_) rmax = std::max(rmax, r);
    for (Real r : P.radius) rmax = std::max(rmax, r);
    PlacedGrid grid = grid_of(P, rmax);
    std::vector<Vec3> pos;
    if (placement_ == "explicit" || placement_ == "file") {
        pos = positions_; // given as is: overlapping states are the user's choice
        check_given_positions(p_, positions_, radii_, file_ids_, geoms, ctx.abort_overlap);
        check_given_pairs(p_, positions_, radii_, file_ids_, file_lines_, ctx.abort_overlap);
    } else if (placement_ == "lattice") {
        const Real a = spacing_ > 0 ? spacing_ : 2.02 * radii_.front();
        const Real r0 = radii_.front();
        std::array<std::int64_t, 3> nd{};
        for (int k = 0; k < 3; ++k)
            nd[k] = std::max<std::int64_t>(
                0, static_cast<std::int64_t>(std::floor((hi_[k] - lo_[k] - 2 * r0) / a)) + 1);
        if (hi_[0] - lo_[0] < 2 * r0 || hi_[1] - lo_[1] < 2 * r0 || hi_[2] - lo_[2] < 2 * r0)
            nd = {0, 0, 0};
        const std::size_t want = radii_.size();
        for (std::int64_t y = 0; y < nd[1] && pos.size() < want; ++y)
            for (std::int64_t z = 0; z < nd[2] && pos.size() < want; ++z)
                for (std::int64_t x = 0; x < nd[0] && pos.size() < want; ++x) {
                    const Vec3 c =
                        lo_ + Vec3(r0 + a * static_cast<Real>(x), r0 + a * static_cast<Real>(y),
                                   r0 + a * static_cast<Real>(z));
                    const Real r = radii_[pos.size()];
                    if (cyl_radius_ > 0 && std::hypot(c.x(), c.y()) > cyl_radius_ - r) continue;
                    if (grid.overlaps(c, r, rmax) || hits_geometry(geoms, c, r)) continue;
                    grid.add(c, r);
                    pos.push_back(c);
                }
        if (pos.size() < want)
            p_.fail(fmt::format("cannot place {} particles on a lattice of spacing {} m in the "
                                "region: only {} fit ({} x {} x {} sites, less those blocked "
                                "by walls or particles); enlarge the region or lower count",
                                want, a, pos.size(), nd[0], nd[1], nd[2]));
    } else {
        Sampler smp{lo_, hi_, cyl_radius_, max_drop_, *ctx.rng, -kInf};
        for (std::size_t k = 0; k < radii_.size(); ++k) {
            const Real r = radii_[k];
            bool ok = false;
            for (std::int64_t t = 0; t < attempts_ && !ok; ++t) {
                Vec3 c;
                if (!smp.draw(r, c)) continue;
                if (grid.overlaps(c, r, rmax) || hits_geometry(geoms, c, r)) continue;
                grid.add(c, r);
                pos.push_back(c);
                ok = true;
            }
            if (!ok)
                p_.fail(fmt::format("cannot place {} non-overlapping particles in the region: "
                                    "only {} fit after {} random tries for the next one; "
                                    "enlarge the region, lower count, or use placement: "
                                    "lattice",
                                    radii_.size(), pos.size(), attempts_));
        }
    }
    for (std::size_t k = 0; k < pos.size(); ++k) {
        Vec3 v = velocities_.empty() ? vel_ : velocities_[k];
        if (spread_ > 0) {
            std::uniform_real_distribution<Real> us(-spread_, spread_);
            v += Vec3(us(*ctx.rng), us(*ctx.rng), us(*ctx.rng));
        }
        append(P, pos[k], v, radii_[k], kSphere * rho_ * std::pow(radii_[k], 3));
        if (!omegas_.empty() && P.has_rotation()) P.omega[P.size() - 1] = omegas_[k];
    }
    next_ = pos.size();
}

Real PlacementSource::next_time() const {
    return dynamic_ && next_ < radii_.size() ? next_time_ : kInf;
}

std::size_t PlacementSource::insert(Real t, ParticleStore& P, const SourceContext& ctx) {
    if (!dynamic_ || next_ >= radii_.size() || t + 1e-12 < next_time_) return 0;
    next_time_ += interval_;
    ++events_;
    Real rmax = 0;
    for (Real r : P.radius) rmax = std::max(rmax, r);
    for (Real r : radii_) rmax = std::max(rmax, r);
    PlacedGrid grid = grid_of(P, rmax);
    Real floor_y = -kInf;
    if (fill_floor_) {
        const Real f = inserted_solid_ / fill_phi_ /
                       (std::numbers::pi * fill_radius_ * fill_radius_ * fill_length_);
        floor_y = cylinder_fill_level(f, fill_radius_) + 2 * rmax;
    }
    Sampler smp{lo_, hi_, cyl_radius_, max_drop_, *ctx.rng, floor_y};
    const std::size_t want = std::min(per_event_, radii_.size() - next_);
    std::size_t fails = 0, added = 0;
    for (std::size_t k = 0; k < want && fails < 20; ++k) {
        const Real r = radii_[next_];
        bool ok = false;
        Vec3 c;
        for (std::int64_t a = 0; a < attempts_ && !ok; ++a) {
            if (!smp.draw(r, c)) continue;
            if (grid.overlaps(c, r, rmax) || hits_geometry(*ctx.geometries, c, r + wall_margin_))
                continue;
            ok = true;
        }
        if (!ok) {
            ++fails;
            continue;
        }
        grid.add(c, r);
        append(P, c, vel_, r, kSphere * rho_ * r * r * r);
        const std::size_t q = P.size() - 1;
        P.f[q] = P.mass[q] * ctx.gravity;
        if (P.has_rotation()) {
            P.inertia[q] = 0.4 * P.mass[q] * r * r;
            P.inv_inertia[q] = 1.0 / P.inertia[q];
        }
        inserted_solid_ += kSphere * r * r * r;
        ++next_;
        ++added;
        last_time_ = t;
    }
    return added;
}

std::string PlacementSource::report() const {
    Real vs = 0, rmin = kInf, rmax = 0;
    for (Real x : radii_) {
        vs += kSphere * x * x * x;
        rmin = std::min(rmin, x);
        rmax = std::max(rmax, x);
    }
    return fmt::format(
        "{} {} particles, solid volume {:.5g} m^3, mass {:.5g} kg (rho_p {:.5g} kg/m^3), radius "
        "{:.4g}-{:.4g} m{}{}",
        radii_.size(), species_name_, vs, vs * rho_, rho_, rmin, rmax,
        psd_ ? fmt::format(" (PSD bounds d = {:.4g}-{:.4g} m, number-mean d {:.4g} m, d_v50 "
                           "{:.4g} m)",
                           psd_->d_min(), psd_->d_max(), psd_->mean_diameter(),
                           psd_->volume_quantile(0.5))
             : "",
        dynamic_ ? fmt::format(", inserted from t = {} s every {} s, {} per batch{}", start_,
                               interval_, per_event_,
                               fill_floor_ ? fmt::format(" above the fill level for a settled "
                                                         "solid fraction phi = {}",
                                                         fill_phi_)
                                           : "")
                 : "");
}

void PlacementSource::save_state(StateWriter& s) const {
    s.put_int("next", static_cast<std::int64_t>(next_));
    s.put_int("events", static_cast<std::int64_t>(events_));
    s.put_real("next_time", next_time_);
    s.put_real("inserted_solid", inserted_solid_);
    s.put_real("last_time", last_time_);
    s.put_int("planned", static_cast<std::int64_t>(radii_.size()));
}

void PlacementSource::load_state(const StateReader& s) {
    if (s.integer("planned") != static_cast<std::int64_t>(radii_.size()))
        s.fail("planned", "another number of planned particles than the config");
    next_ = static_cast<std::size_t>(s.integer("next"));
    events_ = static_cast<std::size_t>(s.integer("events"));
    next_time_ = s.real("next_time");
    inserted_solid_ = s.real("inserted_solid");
    last_time_ = s.real("last_time");
}

} // namespace gmix
