#include "insert.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace gmix {

namespace {
/// Reads a LAMMPS/LIGGGHTS data file of atom_style sphere (the peers' shared start states):
/// "Atoms" rows id type diameter density x y z [ix iy iz], "Velocities" rows id vx vy vz wx wy wz.
/// Particles are taken in order of id; every density must equal the species density.
void read_data_file(const std::string& path, Real rho, Inserter::Group& g) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw ConfigError(
            fmt::format("cannot open data file '{}': {}", path,
                        std::filesystem::exists(path, ec) ? "not a regular file" : "no such file"));
    std::ifstream in(path);
    if (!in) throw ConfigError(fmt::format("cannot open data file '{}'", path));
    struct Row {
        std::int64_t id;
        Vec3 x, v, w;
        Real r;
    };
    std::vector<Row> rows;
    std::map<std::int64_t, std::size_t> by_id;
    std::map<std::int64_t, std::size_t> line_of; // id -> line of its Atoms row
    std::string line, section;
    std::size_t lineno = 0;
    std::int64_t header_atoms = -1;
    std::size_t header_line = 0;
    bool first_line = true;
    while (std::getline(in, line)) {
        ++lineno;
        if (first_line) { // the first line of a LAMMPS data file is a title
            first_line = false;
            continue;
        }
        const auto hash = line.find('#');
        const std::string body = line.substr(0, hash);
        std::istringstream ss(body);
        std::string first;
        if (!(ss >> first)) continue;
        if (std::isalpha(static_cast<unsigned char>(first[0]))) {
            section = first;
            continue;
        }
        if (section.empty()) { // header: "N atoms", box bounds, ...
            std::string what;
            if (ss >> what && what == "atoms") {
                try {
                    header_atoms = std::stoll(first);
                } catch (...) {
                    throw ConfigError(
                        fmt::format("{}:{}: '{} atoms' is not a count", path, lineno, first));
                }
                header_line = lineno;
            }
            continue;
        }
        if (section == "Atoms") {
            Row r{};
            int type = 0;
            Real d = 0, dens = 0;
            std::istringstream rs(body);
            if (!(rs >> r.id >> type >> d >> dens >> r.x.x() >> r.x.y() >> r.x.z()))
                throw ConfigError(
                    fmt::format("{}:{}: expected 'id type diameter density x y z'", path, lineno));
            if (r.id < 1 || type < 1)
                throw ConfigError(fmt::format("{}:{}: atom id {} and type {} must be positive "
                                              "integers (LAMMPS numbering starts at 1)",
                                              path, lineno, r.id, type));
            if (std::fabs(dens - rho) > 1e-9 * rho)
                throw ConfigError(fmt::format("{}:{}: density {} differs from the species "
                                              "density {} kg/m^3",
                                              path, lineno, dens, rho));
            if (!std::isfinite(d) || !(d >= 1e-7))
                throw ConfigError(fmt::format("{}:{}: diameter {} m of atom {}: expected a "
                                              "finite diameter of at least 1e-7 m",
                                              path, lineno, d, r.id));
            if (!r.x.allFinite())
                throw ConfigError(
                    fmt::format("{}:{}: atom {} has a non-finite position", path, lineno, r.id));
            if (const auto dup = line_of.find(r.id); dup != line_of.end())
                throw ConfigError(fmt::format("{}:{}: atom id {} appears twice (also on line "
                                              "{}); ids must be unique",
                                              path, lineno, r.id, dup->second));
            line_of[r.id] = lineno;
            r.r = 0.5 * d;
            r.v = r.w = Vec3::Zero();
            by_id[r.id] = rows.size();
            rows.push_back(r);
        } else if (section == "Velocities") {
            std::istringstream rs(body);
            std::int64_t id = 0;
            Vec3 v = Vec3::Zero(), w = Vec3::Zero();
            if (!(rs >> id >> v.x() >> v.y() >> v.z() >> w.x() >> w.y() >> w.z()))
                throw ConfigError(
                    fmt::format("{}:{}: expected 'id vx vy vz wx wy wz'", path, lineno));
            auto it = by_id.find(id);
            if (it == by_id.end())
                throw ConfigError(fmt::format("{}:{}: velocity of unknown atom id {} (Velocities "
                                              "must follow Atoms)",
                                              path, lineno, id));
            rows[it->second].v = v;
            rows[it->second].w = w;
        }
    }
    if (rows.empty()) throw ConfigError(fmt::format("no 'Atoms' rows in data file '{}'", path));
    if (header_atoms >= 0 && static_cast<std::size_t>(header_atoms) != rows.size())
        throw ConfigError(fmt::format("{}:{}: the header says {} atoms, the Atoms section has {} "
                                      "rows",
                                      path, header_line, header_atoms, rows.size()));
    for (const auto& [id, k] : by_id) {
        g.file_ids.push_back(id);
        g.positions.push_back(rows[k].x);
        g.velocities.push_back(rows[k].v);
        g.omegas.push_back(rows[k].w);
        g.radii.push_back(rows[k].r);
    }
}
} // namespace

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

void Inserter::parse(std::vector<Params>& groups, const std::vector<Species>& species,
                     std::mt19937_64& rng) {
    double planned_total = 0;
    // n: the number of particles group p asks for, known before any is sampled
    auto guard = [&](Params& p, double n, const char* how) {
        if (!(n <= limits.max_particles))
            p.fail(fmt::format("{} gives about {:.3g} particles, more than the {:.3g} a run "
                               "can hold; lower it",
                               how, n, limits.max_particles));
        planned_total += n;
        const double need = planned_total * limits.bytes_per_particle;
        if (limits.available_bytes > 0 && need > limits.available_bytes) {
            const std::string msg = fmt::format(
                "{} gives about {:.3g} particles ({:.3g} in all), which need about {:.3g} GiB, "
                "more than the {:.3g} GiB of memory available here; lower it{}",
                how, n, planned_total, need / 1073741824.0, limits.available_bytes / 1073741824.0,
                limits.memory_error ? " or set checks.memory: warn" : "");
            if (limits.memory_error) p.fail(msg);
            if (limits.warnings) limits.warnings->push_back(msg);
        }
    };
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
        const Real rho = species[static_cast<std::size_t>(g.species)].density;
        g.placement = p.choice("placement", "random", {"random", "lattice", "explicit", "file"},
                               "random non-overlapping fill, a simple cubic lattice, explicit "
                               "positions, or a state file (LAMMPS/LIGGGHTS data file)");
        // how many: count, mass or solid_volume (explicit: the positions)
        std::optional<std::int64_t> count;
        std::optional<Real> volume;
        std::string amount = "count";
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
            count = static_cast<std::int64_t>(g.positions.size());
            guard(p, static_cast<double>(*count), "positions");
            p.consume("count");
        } else if (g.placement == "file") {
            std::string f = p.get<std::string>(
                "file", any(),
                "LAMMPS atom_style sphere data file (id type diameter density x y z ...; "
                "Velocities: id vx vy vz wx wy wz), relative to the config file");
            if (!p.describing()) {
                std::filesystem::path fp(f);
                if (fp.is_relative() && p.file().find('<') == std::string::npos)
                    fp = std::filesystem::path(p.file()).parent_path() / fp;
                try {
                    read_data_file(fp.string(), rho, g);
                } catch (const ConfigError& e) {
                    p.fail_key("file", e.what());
                }
            }
            count = static_cast<std::int64_t>(g.positions.size());
            guard(p, static_cast<double>(*count), "the data file");
            p.consume("count");
        } else {
            count = p.maybe<std::int64_t>("count", gt(0), "number of particles");
            const auto mass =
                p.maybe<Real>("mass", gt(0), "total particle mass (kg), instead of count");
            const auto sv =
                p.maybe<Real>("solid_volume", gt(0), "total solid volume (m^3), instead of count");
            if ((count.has_value() + mass.has_value() + sv.has_value()) != 1)
                p.fail("give exactly one of count, mass (kg) or solid_volume (m^3)");
            if (mass) volume = *mass / rho;
            if (sv) volume = *sv;
            if (mass) amount = fmt::format("mass {:.4g} kg", *mass);
            if (sv) amount = fmt::format("solid_volume {:.4g} m^3", *sv);
        }
        // radius: a number, {uniform: [r_min, r_max]}, {psd: {...}} or {classes: {...}}
        if (g.placement == "file") {
            g.r_min_bound = g.radii.empty() ? 0 : *std::min_element(g.radii.begin(), g.radii.end());
        } else if (!p.has("radius"))
            p.fail("missing required key 'radius' (m: a number, {uniform: [min, max]}, {psd: ...} "
                   "or {classes: ...})");
        if (g.placement != "file") {
            Params rp = p.child(
                "radius", "m: a number, {uniform: [r_min, r_max]}, {psd: {...}}, {classes: {...}}");
            auto fixed_count = [&]() -> std::size_t {
                if (!count)
                    p.fail(
                        "mass or solid_volume needs a size distribution; with a fixed radius give "
                        "count");
                return static_cast<std::size_t>(*count);
            };
            if (rp.is_scalar()) {
                const Real r = p.get<Real>("radius", gt(0), "radius (m)");
                const double nd =
                    count ? static_cast<double>(*count)
                          : std::max(1.0, std::round(*volume /
                                                     (4.0 / 3.0 * std::numbers::pi * r * r * r)));
                guard(p, nd, amount.c_str());
                g.radii.assign(static_cast<std::size_t>(nd), r);
                g.r_min_bound = r;
            } else if (rp.has("uniform")) {
                const std::vector<Real> u = rp.get<std::vector<Real>>(
                    "uniform", gt(0), "[r_min, r_max] (m), uniform in radius");
                if (u.size() != 2 || u[0] > u[1])
                    rp.fail_key("uniform", "expected [r_min, r_max] with 0 < r_min <= r_max (m)");
                std::uniform_real_distribution<Real> dist(u[0], u[1]);
                const std::size_t n = fixed_count();
                guard(p, static_cast<double>(n), "count");
                for (std::size_t k = 0; k < n; ++k) g.radii.push_back(dist(rng));
                g.r_min_bound = u[0];
            } else if (rp.has("psd") || rp.has("classes")) {
                if (rp.has("psd")) {
                    Params q = rp.child("psd", "cumulative volume table");
                    const auto d = q.get<std::vector<Real>>("d", gt(0), "diameters (m), ascending");
                    const auto q3 = q.get<std::vector<Real>>("Q3", in_range(0, 1),
                                                             "cumulative volume fractions");
                    const Real s =
                        q.get<Real>("size_scale", 1.0, gt(0), "factor on every diameter");
                    const std::string lt = q.choice("lower_tail", "linear", {"linear", "clip"},
                                                    "below d_1: linear to 2 d_1 - d_2, or none");
                    const std::string ut =
                        q.choice("upper_tail", "point_mass", {"point_mass", "linear"},
                                 "above d_n: a point mass at d_n, or linear to 2 d_n - d_(n-1)");
                    const std::string cv =
                        q.choice("conversion", "exact", {"exact", "mercury_approx"},
                                 "volume -> number conversion");
                    try {
                        g.psd = Psd::from_table(d, q3, s, lt, ut, cv);
                    } catch (const ConfigError& e) {
                        q.fail(e.what());
                    }
                } else {
                    Params q = rp.child("classes", "discrete diameters");
                    const auto d =
                        q.get<std::vector<Real>>("diameter", gt(0), "class diameters (m)");
                    const auto v = q.get<std::vector<Real>>("volume_fraction", ge(0),
                                                            "volume fraction of each class");
                    const Real s =
                        q.get<Real>("size_scale", 1.0, gt(0), "factor on every diameter");
                    try {
                        g.psd = Psd::from_classes(d, v, s);
                    } catch (const ConfigError& e) {
                        q.fail(e.what());
                    }
                }
                guard(p, count ? static_cast<double>(*count) : *volume / g.psd->mean_volume(),
                      amount.c_str());
                std::vector<Real> dia = count ? g.psd->sample(static_cast<std::size_t>(*count), rng)
                                              : g.psd->sample_volume(*volume, rng);
                for (Real x : dia) g.radii.push_back(0.5 * x);
                g.r_min_bound = 0.5 * g.psd->d_min();
            } else {
                rp.fail(
                    "radius: give a number (m), {uniform: [r_min, r_max]}, {psd: {d, Q3, ...}} or "
                    "{classes: {diameter, volume_fraction}}");
            }
            // the same floor as for data files: below 0.1 um, contact forces other than the
            // ones gmix models dominate, and the time step would be absurdly small
            if (!p.describing() && g.r_min_bound < 0.5e-7)
                p.fail_key("radius", fmt::format("the smallest diameter is {:.3g} m; gmix models "
                                                 "particles of at least 1e-7 m",
                                                 2 * g.r_min_bound));
        }
        if (g.placement != "explicit" && g.placement != "file") {
            Params reg = p.child("region", "box to fill (random, lattice)");
            g.lo = reg.get<Vec3>("min", any(), "lower corner (m)");
            g.hi = reg.get<Vec3>("max", any(), "upper corner (m)");
            g.cyl_radius = reg.get<Real>("cylinder_radius", 0.0, ge(0),
                                         "> 0: also inside this cylinder about the z axis (m)");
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
        if (p.has("insert")) {
            Params q = p.child("insert", "insert during the run, in batches");
            g.dynamic = true;
            if (g.placement != "random") q.fail("insert: needs placement: random");
            g.start = q.get<Real>("start", 0.0, ge(0), "time of the first batch (s)");
            g.interval = q.get<Real>("interval", 0.01, gt(0), "time between batches (s)");
            g.duration =
                q.get<Real>("duration", 0.0, ge(0),
                            "spread the list over this time (s); 0: as many as fit per batch");
            g.per_event = static_cast<std::size_t>(q.get<std::int64_t>(
                "per_batch", 0, ge(0), "particles per batch; 0: from duration"));
            g.wall_margin =
                q.get<Real>("wall_margin", 0.0, ge(0), "extra clearance from every wall (m)");
            g.fill_floor =
                q.get<bool>("fill_floor", false, any(),
                            "raise the region floor with the flat fill level of a horizontal "
                            "cylinder (hsbr.md section 7)");
            g.fill_phi = q.get<Real>("fill_solid_fraction", 0.55, in_range_open_lo(0, 1),
                                     "solid fraction of the settled bulk for the fill level");
            g.fill_radius =
                q.get<Real>("fill_radius", 0.0, ge(0), "cylinder radius for the fill level (m)");
            g.fill_length =
                q.get<Real>("fill_length", 0.0, ge(0), "cylinder length for the fill level (m)");
            g.max_drop = q.get<Real>(
                "max_drop_height", 0.0, ge(0),
                "> 0: insert at most this high above the floor (m), limiting impact speeds");
            if (g.fill_floor && (g.fill_radius <= 0 || g.fill_length <= 0))
                q.fail("fill_floor needs fill_radius and fill_length (m)");
            g.attempts = p.get<std::int64_t>("max_attempts", 2000, gt(0), "");
            if (g.per_event == 0) {
                const Real events =
                    g.duration > 0 ? std::max<Real>(1, std::floor(g.duration / g.interval)) : 1;
                g.per_event =
                    static_cast<std::size_t>(std::ceil(static_cast<Real>(g.radii.size()) / events));
            }
            g.next_time = g.start;
        } else if (g.placement != "explicit" && g.placement != "file") {
            std::sort(g.radii.begin(), g.radii.end(), std::greater<>()); // largest first fills best
        }
        groups_.push_back(std::move(g));
    }
}

namespace {
struct Sampler {
    const Inserter::Group& g;
    std::mt19937_64& rng;
    Real floor_y;
    bool draw(Real r, Vec3& c) {
        const Real ylo = std::max(g.lo[1], floor_y);
        const Real yhi = g.max_drop > 0 ? std::min(g.hi[1], ylo + g.max_drop) : g.hi[1];
        if (g.hi[0] - g.lo[0] <= 2 * r || yhi - ylo <= 2 * r || g.hi[2] - g.lo[2] <= 2 * r)
            return false;
        std::uniform_real_distribution<Real> ux(g.lo[0] + r, g.hi[0] - r), uy(ylo + r, yhi - r),
            uz(g.lo[2] + r, g.hi[2] - r);
        c = Vec3(ux(rng), uy(rng), uz(rng));
        if (g.cyl_radius > 0 && std::hypot(c.x(), c.y()) > g.cyl_radius - r) return false;
        return true;
    }
};
} // namespace

/// Given positions (a data file, explicit) must have their centres in front of every wall
/// element and overlap no wall by more than abort_overlap R: a particle outside the vessel or
/// deep in a wall would be shot out at the first step.
static void check_given_positions(const Inserter::Group& g, const std::vector<Geometry*>& geoms,
                                  Real abort_overlap) {
    const std::size_t n = g.positions.size();
    const std::vector<Index> el0(n, 0);
    std::vector<Index> el(n);
    std::vector<Real> d(n);
    std::vector<Vec3> nrm(n), vel(n);
    for (const Geometry* geo : geoms)
        for (int e = 0; e < geo->elements(); ++e) {
            std::fill(el.begin(), el.end(), static_cast<Index>(e));
            SphereBatch b;
            b.n = n;
            b.x = g.positions.data();
            b.radius = g.radii.data();
            b.element = el.data();
            SurfaceHits h{d.data(), nrm.data(), vel.data()};
            if (n) geo->query(b, h);
            for (std::size_t k = 0; k < n; ++k) {
                const Real r = g.radii[k], overlap = r - d[k];
                if (d[k] >= 0 && overlap <= abort_overlap * r) continue;
                const Vec3& x = g.positions[k];
                const std::string who = g.file_ids.empty()
                                            ? fmt::format("position {}", k)
                                            : fmt::format("atom id {}", g.file_ids[k]);
                g.p.fail(d[k] < 0
                             ? fmt::format("{} at ({:.4g}, {:.4g}, {:.4g}) m lies behind a "
                                           "wall ({}) by {:.3g} m, outside the space the "
                                           "walls enclose; move it or fix the geometry",
                                           who, x.x(), x.y(), x.z(), geo->element_name(e), -d[k])
                             : fmt::format("{} at ({:.4g}, {:.4g}, {:.4g}) m overlaps a wall "
                                           "({}) by {:.3g} R, more than checks.abort_overlap "
                                           "= {}; move it or fix the geometry",
                                           who, x.x(), x.y(), x.z(), geo->element_name(e),
                                           overlap / r, abort_overlap));
            }
        }
}

void Inserter::place_initial(const std::vector<Geometry*>& geoms, ParticleStore& P,
                             const std::vector<Species>& species, std::mt19937_64& rng) {
    Real rmax_all = 0;
    for (const auto& g : groups_)
        for (Real r : g.radii) rmax_all = std::max(rmax_all, r);
    for (const auto& s : P.radius) rmax_all = std::max(rmax_all, s);
    PlacedGrid grid(2 * std::max<Real>(rmax_all, 1e-12));
    for (std::size_t k = 0; k < P.size(); ++k) grid.add(P.x[k], P.radius[k], k);

    for (auto& g : groups_) {
        if (g.dynamic) continue;
        const Real rho = species[static_cast<std::size_t>(g.species)].density;
        std::vector<Real>& radii = g.radii;
        std::vector<Vec3> pos;
        if (g.placement == "explicit" || g.placement == "file") {
            pos = g.positions; // given as is: overlapping states are the user's choice
            check_given_positions(g, geoms, limits.abort_overlap);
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
            const std::size_t want = radii.size();
            for (std::int64_t y = 0; y < nd[1] && pos.size() < want; ++y)
                for (std::int64_t z = 0; z < nd[2] && pos.size() < want; ++z)
                    for (std::int64_t x = 0; x < nd[0] && pos.size() < want; ++x) {
                        const Vec3 c = g.lo + Vec3(r0 + a * static_cast<Real>(x),
                                                   r0 + a * static_cast<Real>(y),
                                                   r0 + a * static_cast<Real>(z));
                        const Real r = radii[pos.size()];
                        if (g.cyl_radius > 0 && std::hypot(c.x(), c.y()) > g.cyl_radius - r)
                            continue;
                        if (grid.overlaps(c, r, rmax_all) || hits_geometry(geoms, c, r)) continue;
                        grid.add(c, r, P.size() + pos.size());
                        pos.push_back(c);
                    }
            if (pos.size() < want)
                g.p.fail(
                    fmt::format("cannot place {} particles on a lattice of spacing {} m in the "
                                "region: only {} fit ({} x {} x {} sites, less those blocked "
                                "by walls or particles); enlarge the region or lower count",
                                want, a, pos.size(), nd[0], nd[1], nd[2]));
        } else {
            Sampler smp{g, rng, -kInf};
            for (std::size_t k = 0; k < radii.size(); ++k) {
                const Real r = radii[k];
                bool ok = false;
                for (std::int64_t t = 0; t < g.attempts && !ok; ++t) {
                    Vec3 c;
                    if (!smp.draw(r, c)) continue;
                    if (grid.overlaps(c, r, rmax_all) || hits_geometry(geoms, c, r)) continue;
                    grid.add(c, r, P.size() + pos.size());
                    pos.push_back(c);
                    ok = true;
                }
                if (!ok)
                    g.p.fail(fmt::format("cannot place {} non-overlapping particles in the region: "
                                         "only {} fit after {} random tries for the next one; "
                                         "enlarge the region, lower count, or use placement: "
                                         "lattice",
                                         radii.size(), pos.size(), g.attempts));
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
            if (!g.omegas.empty() && P.has_rotation()) P.omega[q] = g.omegas[k];
        }
        g.next = pos.size();
    }
}

bool Inserter::pending() const {
    for (const auto& g : groups_)
        if (g.dynamic && g.next < g.radii.size()) return true;
    return false;
}

bool Inserter::due(Real t) const {
    for (const auto& g : groups_)
        if (g.dynamic && g.next < g.radii.size() && t + 1e-12 >= g.next_time) return true;
    return false;
}

std::size_t Inserter::insert_due(Real t, const std::vector<Geometry*>& geoms, ParticleStore& P,
                                 const std::vector<Species>& species, std::mt19937_64& rng,
                                 const Vec3& gv) {
    std::size_t added = 0;
    for (auto& g : groups_) {
        if (!g.dynamic || g.next >= g.radii.size() || t + 1e-12 < g.next_time) continue;
        g.next_time += g.interval;
        ++g.events;
        Real rmax = 0;
        for (Real r : P.radius) rmax = std::max(rmax, r);
        for (Real r : g.radii) rmax = std::max(rmax, r);
        PlacedGrid grid(2 * rmax);
        for (std::size_t k = 0; k < P.size(); ++k) grid.add(P.x[k], P.radius[k], k);
        Real floor_y = -kInf;
        if (g.fill_floor) {
            const Real f = g.inserted_solid / g.fill_phi /
                           (std::numbers::pi * g.fill_radius * g.fill_radius * g.fill_length);
            floor_y = cylinder_fill_level(f, g.fill_radius) + 2 * rmax;
        }
        Sampler smp{g, rng, floor_y};
        const std::size_t want = std::min(g.per_event, g.radii.size() - g.next);
        std::size_t fails = 0;
        const Real rho = species[static_cast<std::size_t>(g.species)].density;
        for (std::size_t k = 0; k < want && fails < 20; ++k) {
            const Real r = g.radii[g.next];
            bool ok = false;
            Vec3 c;
            for (std::int64_t a = 0; a < g.attempts && !ok; ++a) {
                if (!smp.draw(r, c)) continue;
                if (grid.overlaps(c, r, rmax) || hits_geometry(geoms, c, r + g.wall_margin))
                    continue;
                ok = true;
            }
            if (!ok) {
                ++fails;
                continue;
            }
            grid.add(c, r, P.size());
            const std::size_t q = P.size();
            P.resize(q + 1);
            P.id[q] = static_cast<std::int64_t>(q);
            P.x[q] = c;
            P.v[q] = g.vel;
            P.radius[q] = r;
            P.mass[q] = 4.0 / 3.0 * std::numbers::pi * rho * r * r * r;
            P.inv_mass[q] = 1.0 / P.mass[q];
            P.species[q] = g.species;
            P.f[q] = P.mass[q] * gv;
            if (P.has_rotation()) {
                P.inertia[q] = 0.4 * P.mass[q] * r * r;
                P.inv_inertia[q] = 1.0 / P.inertia[q];
            }
            g.inserted_solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
            ++g.next;
            ++added;
            g.last_time = t;
        }
    }
    return added;
}

std::vector<Real> Inserter::planned_radius() const {
    std::vector<Real> r;
    for (const auto& g : groups_) r.insert(r.end(), g.radii.begin(), g.radii.end());
    return r;
}
std::vector<int> Inserter::planned_species() const {
    std::vector<int> s;
    for (const auto& g : groups_) s.insert(s.end(), g.radii.size(), g.species);
    return s;
}
std::vector<Real> Inserter::species_r_min(std::size_t n) const {
    std::vector<Real> m(n, kInf);
    for (const auto& g : groups_) {
        Real lo = g.r_min_bound;
        for (Real r : g.radii) lo = std::min(lo, r);
        m[static_cast<std::size_t>(g.species)] =
            std::min(m[static_cast<std::size_t>(g.species)], lo);
    }
    return m;
}

std::string Inserter::report(const std::vector<Species>& species) const {
    std::string r;
    for (std::size_t k = 0; k < groups_.size(); ++k) {
        const auto& g = groups_[k];
        Real vs = 0, rmin = kInf, rmax = 0;
        for (Real x : g.radii) {
            vs += 4.0 / 3.0 * std::numbers::pi * x * x * x;
            rmin = std::min(rmin, x);
            rmax = std::max(rmax, x);
        }
        const Real rho = species[static_cast<std::size_t>(g.species)].density;
        r += fmt::format(
            "  particles[{}]: {} {} particles, solid volume {:.5g} m^3, mass {:.5g} kg (rho_p "
            "{:.5g} "
            "kg/m^3), radius {:.4g}-{:.4g} m{}{}\n",
            k, g.radii.size(), species[static_cast<std::size_t>(g.species)].name, vs, vs * rho, rho,
            rmin, rmax,
            g.psd ? fmt::format(
                        " (PSD bounds d = {:.4g}-{:.4g} m, number-mean d {:.4g} m, d_v50 {:.4g} m)",
                        g.psd->d_min(), g.psd->d_max(), g.psd->mean_diameter(),
                        g.psd->volume_quantile(0.5))
                  : "",
            g.dynamic ? fmt::format(", inserted from t = {} s every {} s, {} per batch{}", g.start,
                                    g.interval, g.per_event,
                                    g.fill_floor
                                        ? fmt::format(" above the fill level for a settled solid "
                                                      "fraction phi = {}",
                                                      g.fill_phi)
                                        : "")
                      : "");
    }
    return r;
}

void Inserter::save(StateWriter& w) const {
    w.put_int("groups", static_cast<std::int64_t>(groups_.size()));
    for (std::size_t k = 0; k < groups_.size(); ++k) {
        const Group& g = groups_[k];
        StateWriter s = w.sub(fmt::format("group{}", k));
        s.put_int("next", static_cast<std::int64_t>(g.next));
        s.put_int("events", static_cast<std::int64_t>(g.events));
        s.put_real("next_time", g.next_time);
        s.put_real("inserted_solid", g.inserted_solid);
        s.put_real("last_time", g.last_time);
        s.put_int("planned", static_cast<std::int64_t>(g.radii.size()));
    }
}

void Inserter::load(const StateReader& r) {
    if (r.integer("groups") != static_cast<std::int64_t>(groups_.size()))
        r.fail("groups", "another number of particle groups than the config");
    for (std::size_t k = 0; k < groups_.size(); ++k) {
        Group& g = groups_[k];
        StateReader s = r.sub(fmt::format("group{}", k));
        if (s.integer("planned") != static_cast<std::int64_t>(g.radii.size()))
            s.fail("planned", "another number of planned particles than the config");
        g.next = static_cast<std::size_t>(s.integer("next"));
        g.events = static_cast<std::size_t>(s.integer("events"));
        g.next_time = s.real("next_time");
        g.inserted_solid = s.real("inserted_solid");
        g.last_time = s.real("last_time");
    }
}

} // namespace gmix
