// The mesh wall: exact sphere-triangle distance, STL reading, patches and the one-contact rule,
// and a sphere bouncing on a two-triangle floor exactly as on the analytic plane.
#include "trimesh.hpp"

#include <gmix/geometry/motion.hpp>

#include <doctest/doctest.h>
#include <gmix/plugin/registry.hpp>
#include <gmix/testing/harness.hpp>

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <random>

using namespace gmix;

namespace {
const std::filesystem::path kDir = std::filesystem::temp_directory_path() / "gmix_mesh_test";

/// ASCII STL of the given triangles.
std::string write_stl(const std::string& name, const Mesh& m) {
    std::filesystem::create_directories(kDir);
    const auto path = kDir / name;
    std::ofstream o(path);
    o << "solid test\n";
    for (const auto& t : m.triangles) {
        o << " facet normal 0 0 0\n  outer loop\n";
        for (int c = 0; c < 3; ++c) {
            const Vec3& v = m.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(c)])];
            o << fmt::format("   vertex {:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z());
        }
        o << "  endloop\n endfacet\n";
    }
    o << "endsolid test\n";
    return path.string();
}

Mesh square(Real L) { // [-L, L]^2 in the plane z = 0, two triangles, normal +z
    Mesh m;
    m.vertices = {Vec3(-L, -L, 0), Vec3(L, -L, 0), Vec3(L, L, 0), Vec3(-L, L, 0)};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

Mesh cube(Real a) { // [0, a]^3, outward normals
    Mesh m;
    std::array<Vec3, 8> c;
    for (int k = 0; k < 8; ++k) c[k] = Vec3(k & 1 ? a : 0, k & 2 ? a : 0, k & 4 ? a : 0);
    m.add_box(c);
    return m;
}

struct Wall {
    PluginRegistry reg;
    ComponentPtr c;
    Geometry* g = nullptr;
    explicit Wall(const std::string& stl, const std::string& extra = "") {
        reg.load(std::string(GMIX_TEST_PLUGIN_DIR) + "/libgmix_mesh.so");
        Params p = Params::from_string(fmt::format("file: '{}'\n{}", stl, extra));
        c = reg.create(Kind::geometry, "mesh", p);
        g = static_cast<Geometry*>(c.get());
    }
    /// Distance and normal of one sphere to element e (with the contact's memory byte and the
    /// query's margin, if given).
    std::pair<Real, Vec3> hit(const Vec3& x, Real r, int e = 0, std::uint8_t* memory = nullptr,
                              Real margin = kInf) const {
        Real d = 0;
        Vec3 n, v;
        const Index el = e;
        SphereBatch sb{1, &x, &r, &el, memory, margin};
        SurfaceHits h{&d, &n, &v};
        g->query(sb, h);
        return {d, n};
    }
    /// Elements the sphere touches.
    std::vector<int> touching(const Vec3& x, Real r) const {
        std::vector<int> out;
        for (int e = 0; e < g->elements(); ++e)
            if (r - hit(x, r, e).first > 0) out.push_back(e);
        return out;
    }
};
} // namespace

TEST_CASE("closest point on a triangle: never farther than a dense sampling, and at most its "
          "spacing nearer, in face, edge and vertex regions") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<Real> u(-1, 1);
    int regions[7] = {0, 0, 0, 0, 0, 0, 0};
    for (int trial = 0; trial < 60; ++trial) {
        const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
        const Vec3 p(2 * u(rng), 2 * u(rng), 2 * u(rng));
        const Closest q = closest_on_triangle(p, a, b, c);
        ++regions[q.region];
        const int N = 300;
        Real best = kInf;
        for (int i = 0; i <= N; ++i)
            for (int j = 0; i + j <= N; ++j) {
                const Vec3 s = a + (b - a) * (Real(i) / N) + (c - a) * (Real(j) / N);
                best = std::min(best, (p - s).norm());
            }
        const Real h = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) / N;
        const Real d = (p - q.q).norm();
        CHECK(d <= best + 1e-12);
        CHECK(d >= best - h);
        // the point lies on the triangle: barycentric coordinates in [0, 1]
        const Vec3 n = (b - a).cross(c - a);
        CHECK(std::fabs((q.q - a).dot(n.normalized())) < 1e-12);
    }
    // every kind of region was exercised
    CHECK(regions[0] > 0);
    CHECK(regions[1] + regions[2] + regions[3] > 0);
    CHECK(regions[4] + regions[5] + regions[6] > 0);
}

TEST_CASE("STL: ASCII and binary give the same welded mesh; bad files name the problem") {
    const Mesh m = cube(0.01);
    const std::string ascii = write_stl("cube.stl", m);
    const TriMesh a = read_stl(ascii);
    CHECK(a.t.size() == 12);
    CHECK(a.v.size() == 8); // welded
    {
        std::ofstream o(kDir / "cube_bin.stl", std::ios::binary);
        char header[80] = {};
        o.write(header, 80);
        const std::uint32_t n = 12;
        o.write(reinterpret_cast<const char*>(&n), 4);
        for (const auto& t : m.triangles) {
            float f[12] = {};
            for (int c = 0; c < 3; ++c)
                for (int k = 0; k < 3; ++k)
                    f[3 + 3 * c + k] = static_cast<float>(
                        m.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(c)])][k]);
            o.write(reinterpret_cast<const char*>(f), 48);
            const std::uint16_t attr = 0;
            o.write(reinterpret_cast<const char*>(&attr), 2);
        }
    }
    const TriMesh b = read_stl((kDir / "cube_bin.stl").string());
    CHECK(b.t.size() == 12);
    CHECK(b.v.size() == 8);
    TriMesh c = b;
    c.build(30, 1e-20);
    CHECK(c.patches.size() == 6);
    CHECK(c.open_edges == 0);
    CHECK(c.flipped_edges == 0);
    // degenerate triangle
    Mesh d = m;
    d.triangles.push_back({0, 1, 1});
    TriMesh dm = read_stl(write_stl("degenerate.stl", d));
    CHECK_THROWS_WITH_AS(dm.build(30, 1e-20), doctest::Contains("degenerate"), ConfigError);
    // an edge of three triangles
    Mesh nm = m;
    nm.vertices.emplace_back(0.005, 0.02, 0.02);
    nm.triangles.push_back({0, 1, static_cast<std::int32_t>(nm.vertices.size() - 1)});
    TriMesh nmm = read_stl(write_stl("nonmanifold.stl", nm));
    CHECK_THROWS_WITH_AS(nmm.build(30, 1e-20), doctest::Contains("non-manifold"), ConfigError);
    std::ofstream(kDir / "junk.stl") << "not a mesh\n";
    CHECK_THROWS_WITH_AS(read_stl((kDir / "junk.stl").string()), doctest::Contains("neither"),
                         ConfigError);
}

TEST_CASE("one contact per patch: a flat face of two triangles, a convex edge and corner of a "
          "cube give one contact; an inner corner gives three") {
    const Real a = 0.01, r = 0.001;
    Wall w(write_stl("cube_w.stl", cube(a)));
    REQUIRE(w.g->elements() == 6);
    // on the top face, over the diagonal shared by its two triangles
    CHECK(w.touching(Vec3(0.5 * a, 0.5 * a, a + 0.9 * r), r).size() == 1);
    CHECK(w.touching(Vec3(0.3 * a, 0.3 * a, a + 0.9 * r), r).size() == 1);
    // beyond the convex edge y = a, z = a, in its Voronoi region
    const Real s = 0.9 * r / std::sqrt(2.0);
    CHECK(w.touching(Vec3(0.5 * a, a + s, a + s), r).size() == 1);
    // beyond the convex corner (a, a, a)
    const Real t = 0.9 * r / std::sqrt(3.0);
    CHECK(w.touching(Vec3(a + t, a + t, a + t), r).size() == 1);
    // the normal of the edge contact points from the edge to the centre
    {
        const std::vector<int> e = w.touching(Vec3(0.5 * a, a + s, a + s), r);
        const auto [d, n] = w.hit(Vec3(0.5 * a, a + s, a + s), r, e[0]);
        CHECK(d == doctest::Approx(0.9 * r));
        CHECK(n.y() == doctest::Approx(1 / std::sqrt(2.0)));
        CHECK(n.z() == doctest::Approx(1 / std::sqrt(2.0)));
    }
    // inside the cube, in the corner at the origin, touching three faces
    CHECK(w.touching(Vec3(0.9 * r, 0.9 * r, 0.9 * r), r).size() == 3);
    // inside, touching the floor only
    CHECK(w.touching(Vec3(0.5 * a, 0.5 * a, 0.9 * r), r).size() == 1);
}

TEST_CASE("a sphere bouncing on a floor of two triangles, on their shared diagonal, moves "
          "exactly as on the analytic plane") {
    const std::string stl = write_stl("floor.stl", square(0.05));
    auto run = [&](const std::string& geometry) {
        const std::string yaml = fmt::format(R"(
time: {{dt: 1.0e-6, end: 0.01}}
gravity: [0, 0, -9.81]
species: [{{name: s, density: 2500}}]
particles:
  - {{species: s, placement: explicit, radius: 0.001, positions: [[0.002, 0.002, 0.0015]],
     velocities: [[0, 0, -0.3]]}}
contact:
  - {{model: hertz, E: 1.0e9, nu: 0.3, restitution: 0.6}}
geometry:
  - {}
)",
                                             geometry);
        testing::Harness h(yaml);
        h.scene->advance(10000);
        return std::pair{h.particles().x[0], h.particles().v[0]};
    };
    const auto [xp, vp] = run("{model: plane, point: [0, 0, 0], normal: [0, 0, 1]}");
    const auto [xm, vm] = run(fmt::format("{{model: mesh, file: '{}'}}", stl));
    CHECK(vp.z() > 0); // it bounced
    CHECK((xm - xp).norm() <= 1e-12 * xp.norm());
    CHECK((vm - vp).norm() <= 1e-9 * vp.norm());
}

TEST_CASE("side memory: a sphere driven deep into a thin plate comes back out on its own side; "
          "without it, it is pushed out of the far side") {
    const std::string stl = write_stl("thin_plate.stl", square(0.02));
    auto run = [&](bool memory) {
        const std::string yaml = fmt::format(R"(
time: {{dt: 2.0e-6, end: 0.05, v_check: 1.0, dt_check: warn}}
gravity: [0, 0, 0]
species: [{{name: s, density: 2500}}]
particles:
  - {{species: s, placement: explicit, radius: 0.001, positions: [[0.003, 0.002, 0.0011]],
     velocities: [[0, 0, -1.0]]}}
contact:
  - {{model: hertz, E: 1.0e7, nu: 0.3, stiffness_scale: 6.5e-4, restitution: 0.9}}
geometry:
  - {{model: mesh, file: '{}', side_memory: {}}}
checks: {{abort_overlap: 5.0, warn_overlap: 5.0}}
)",
                                             stl, memory ? "true" : "false");
        testing::Harness h(yaml);
        Real deepest = 0; // the centre's deepest point below the plate
        for (int k = 0; k < 25000; ++k) {
            h.scene->advance(1);
            deepest = std::min(deepest, h.particles().x[0].z());
        }
        return std::tuple{h.particles().x[0], h.particles().v[0], deepest};
    };
    const auto [xm, vm, dm] = run(true);
    const auto [xn, vn, dn] = run(false);
    MESSAGE("side memory: deepest centre " << dm << " m, end z " << xm.z() << " m, vz " << vm.z()
                                           << " m/s; without: end z " << xn.z() << " m, vz "
                                           << vn.z());
    // the overlap exceeded R (= R* on a wall): the centre went past the plate's plane
    CHECK(dm < 0);
    CHECK(dn < 0);
    // with the memory it comes back up, without it is pushed on downwards
    CHECK(xm.z() > 0.001);
    CHECK(vm.z() > 0);
    CHECK(xn.z() < -0.001);
    CHECK(vn.z() < 0);
}

TEST_CASE("side memory holds across triangles of a patch whose orientations disagree") {
    Mesh m = square(0.02);
    m.triangles[1] = {0, 3, 2}; // the second triangle's normal points down
    Wall w(write_stl("flipped_square.stl", m));
    REQUIRE(w.g->elements() == 1);
    CHECK(w.g->report().find("1 edges with disagreeing normals") != std::string::npos);
    const Real r = 0.001;
    std::uint8_t memory = 0;
    auto distance = [&](const Vec3& x) { return w.hit(x, r, 0, &memory, 0); };
    // the contact starts above triangle 0 (x > y) and slides over the diagonal onto triangle 1
    const auto [d0, n0] = distance(Vec3(0.01, -0.005, 0.0008));
    CHECK(d0 == doctest::Approx(0.0008));
    CHECK(n0.z() == doctest::Approx(1));
    const auto [d1, n1] = distance(Vec3(-0.01, 0.005, 0.0008));
    CHECK(d1 == doctest::Approx(0.0008));
    CHECK(n1.z() == doctest::Approx(1));
    // pushed below the plate while the contact lasts, it is still pushed back up
    const auto [d2, n2] = distance(Vec3(-0.01, 0.005, -0.0003));
    CHECK(d2 == doctest::Approx(-0.0003));
    CHECK(n2.z() == doctest::Approx(1));
}

TEST_CASE("rotation schedule: the angle is the exact integral of a piecewise-linear speed") {
    Params p =
        Params::from_string("axis: [0, 0, 2]\nrpm_schedule: {t: [0, 1, 3], rpm: [0, 60, 60]}\n");
    const Rotation r = Rotation::parse(p);
    const Real pi = std::numbers::pi;
    // omega = 2 pi t rad/s up to t = 1, then 2 pi: angle pi t^2, then pi + 2 pi (t - 1)
    CHECK(r.speed(0.5) == doctest::Approx(pi));
    CHECK(r.angle(0.5) == doctest::Approx(pi / 4));
    CHECK(r.angle(2.0) == doctest::Approx(3 * pi));
    CHECK(r.angle(5.0) == doctest::Approx(9 * pi)); // constant after the last point
    CHECK(r.at(2.0).omega.z() == doctest::Approx(2 * pi));
    CHECK(r.at(2.0).omega.x() == 0.0);
    Params bad = Params::from_string("rpm_schedule: {t: [0, 0], rpm: [0, 60]}\n");
    CHECK_THROWS_WITH_AS(Rotation::parse(bad), doctest::Contains("the times must increase"),
                         ConfigError);
}

TEST_CASE("a rotating mesh: at time t it is the static mesh turned by the scheduled angle, and "
          "the wall velocity at the contact is omega x r") {
    const Real a = 0.01, r = 0.001;
    Mesh centred = cube(a); // x and y in [-a/2, a/2]: the axis z passes through its centre
    for (Vec3& v : centred.vertices) v -= Vec3(0.5 * a, 0.5 * a, 0);
    const std::string stl = write_stl("cube_rot.stl", centred);
    Wall w(stl, "motion: {axis: [0, 0, 1], point: [0, 0, 0], "
                "rpm_schedule: {t: [0, 0.5], rpm: [0, 30]}}\n");
    const Real t = 0.8;
    w.g->advance(t - 1e-4, 1e-4);
    // angle at 0.8 s: ramp to pi rad/s over 0.5 s (pi/4 rad), then 0.3 s at pi rad/s
    const Real angle = std::numbers::pi / 4 + 0.3 * std::numbers::pi;
    Wall s(stl, fmt::format("rotation_deg: [0, 0, {:.17g}]\n", angle * 180 / std::numbers::pi));
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<Real> u(-0.012, 0.012);
    int touching = 0;
    for (int trial = 0; trial < 200; ++trial) {
        const Vec3 x(u(rng), u(rng), 0.005 + u(rng));
        for (int e = 0; e < 6; ++e) {
            Real dr = 0, ds = 0;
            Vec3 nr, ns, vr, vs;
            Index el = e;
            SphereBatch sb{1, &x, &r, &el};
            SurfaceHits hr{&dr, &nr, &vr}, hs{&ds, &ns, &vs};
            w.g->query(sb, hr);
            s.g->query(sb, hs);
            CHECK(dr == doctest::Approx(ds).epsilon(1e-9).scale(a));
            if (ds < 0.5 * a) CHECK((nr - ns).norm() < 1e-6);
            if (dr < r) {
                ++touching;
                const Vec3 q = x - 0.5 * (r + dr) * nr; // the contact point (mid-overlap)
                const Vec3 expect = Vec3(0, 0, std::numbers::pi).cross(q);
                CHECK((vr - expect).norm() < 1e-9);
            }
        }
    }
    CHECK(touching > 0);
    CHECK(w.g->max_surface_speed() == doctest::Approx(std::numbers::pi * std::hypot(0.005, 0.005)));
}

namespace {
/// The nearest triangle of patch e by a full scan: the lowest index among exact ties.
TriMesh::Nearest scan(const TriMesh& m, std::size_t e, const Vec3& x) {
    TriMesh::Nearest best;
    for (std::int32_t k : m.patches[e]) {
        const auto& w = m.t[static_cast<std::size_t>(k)];
        const Closest c = closest_on_triangle(x, m.v[w[0]], m.v[w[1]], m.v[w[2]]);
        const Real d2 = (x - c.q).squaredNorm();
        if (d2 < best.d2) best = {k, c, d2};
    }
    return best;
}

Mesh fan(Real R, int n) { // a disc in z = 0 of n slivers about its centre, normal +z
    Mesh m;
    m.vertices.push_back(Vec3::Zero());
    for (int k = 0; k < n; ++k) {
        const Real a = 2 * std::numbers::pi * k / n;
        m.vertices.emplace_back(R * std::cos(a), R * std::sin(a), 0);
    }
    for (int k = 0; k < n; ++k) m.triangles.push_back({0, 1 + k, 1 + (k + 1) % n});
    return m;
}
} // namespace

TEST_CASE("the box tree of a patch finds exactly the triangle and distance a full scan finds, "
          "also where it cuts long triangles into pieces, and stops at a cutoff") {
    Mesh cyl;
    cyl.add_cylinder(0.05, 0, 0.1, 400, false); // 800 facets, one patch
    struct Case {
        const char* name;
        Mesh mesh;
        Real half; // points in [-half, half]^2 x [zlo, zhi]
        Real zlo, zhi;
    };
    const std::vector<Case> cases{{"cylinder.stl", cyl, 0.07, -0.02, 0.12},
                                  {"fan.stl", fan(0.04, 3000), 0.05, -0.01, 0.01}};
    for (const Case& c : cases) {
        CAPTURE(c.name);
        TriMesh m = read_stl(write_stl(c.name, c.mesh));
        m.build(30, 1e-20);
        REQUIRE(m.patches.size() == 1);
        REQUIRE(m.trees[0].size() > 100);
        // the fan's slivers overlap wholesale: the tree holds them in pieces, within the budget
        if (std::string(c.name) == "fan.stl") {
            CHECK(m.tree_tris[0].size() > 2 * m.patches[0].size());
            CHECK(m.tree_tris[0].size() <= 32 * m.patches[0].size());
        }
        std::mt19937_64 rng(4);
        std::uniform_real_distribution<Real> u(-c.half, c.half), uz(c.zlo, c.zhi);
        for (int trial = 0; trial < 600; ++trial) {
            Vec3 x(u(rng), u(rng), uz(rng));
            if (trial % 10 == 0) x.head<2>() *= 1e-3; // over the fan's centre: exact ties
            const TriMesh::Nearest n = m.nearest(0, x), want = scan(m, 0, x);
            CHECK(n.tri == want.tri);
            CHECK(n.d2 == want.d2);
            CHECK(n.c.region == want.c.region);
            // with a cutoff: the same answer inside it, none beyond it
            const Real cut2 = want.d2 * (trial % 2 ? 1.5 : 0.9);
            const TriMesh::Nearest k = m.nearest(0, x, cut2);
            if (want.d2 < cut2) {
                CHECK(k.tri == want.tri);
                CHECK(k.d2 == want.d2);
            } else {
                CHECK(k.tri == -1);
                CHECK(k.d2 == cut2);
            }
        }
    }
}

TEST_CASE("a mesh query with a margin reports the same contact within radius + margin and at "
          "least radius + margin beyond it") {
    Wall w(write_stl("fan_query.stl", fan(0.04, 500)));
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<Real> u(-0.025, 0.025), uz(0.0005, 0.01);
    int near = 0, far = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const Vec3 x(u(rng), u(rng), uz(rng));
        const Real r = 0.002, margin = 0.001;
        const auto [d_all, n_all] = w.hit(x, r);
        const auto [d_cut, n_cut] = w.hit(x, r, 0, nullptr, margin);
        CHECK(d_all == doctest::Approx(std::fabs(x.z())).epsilon(1e-12));
        if (d_all < r + margin) {
            ++near;
            CHECK(d_cut == d_all);
            CHECK(n_cut == n_all);
        } else {
            ++far;
            CHECK(d_cut >= r + margin);
        }
    }
    CHECK(near > 50);
    CHECK(far > 50);
}

TEST_CASE("translation: displacement and velocity of a velocity schedule plus an oscillation are "
          "the closed forms") {
    Params p =
        Params::from_string("velocity_schedule: {t: [0, 1, 2], vx: [0, 2, 2], vy: [1, 1, 1]}\n"
                            "oscillation: {amplitude: [0, 0, 0.01], frequency: 5, phase: 0.3}\n");
    const Translation tr = Translation::parse(p);
    REQUIRE(tr.active());
    const Real w = 10 * std::numbers::pi;
    auto dz = [&](Real t) { return 0.01 * (std::sin(w * t + 0.3) - std::sin(0.3)); };
    // vx = 2t up to t = 1, then 2: x = t^2, then 1 + 2 (t - 1); vy = 1: y = t
    for (Real t : {0.0, 0.25, 0.5, 1.0, 1.5, 3.0}) {
        const Real x = t <= 1 ? t * t : 1 + 2 * (t - 1);
        const Vec3 d = tr.displacement(t), v = tr.velocity(t);
        CHECK(d.x() == doctest::Approx(x).epsilon(1e-14));
        CHECK(d.y() == doctest::Approx(t).epsilon(1e-14));
        CHECK(d.z() == doctest::Approx(dz(t)).epsilon(1e-12).scale(1e-3));
        CHECK(v.x() == doctest::Approx(t <= 1 ? 2 * t : 2.0).epsilon(1e-14));
        CHECK(v.z() == doctest::Approx(0.01 * w * std::cos(w * t + 0.3)).epsilon(1e-12));
        CHECK(v.norm() <= tr.max_speed() * (1 + 1e-12));
    }
    CHECK(tr.displacement(0).norm() == 0.0); // placed where the config put it
    Params bad = Params::from_string("velocity_schedule: {t: [0, 1], vx: [1]}\n");
    CHECK_THROWS_WITH_AS(Translation::parse(bad), doctest::Contains("one entry per time"),
                         ConfigError);
    Params nof = Params::from_string("oscillation: {amplitude: [0.01, 0, 0]}\n");
    CHECK_THROWS_AS(Translation::parse(nof), ConfigError); // frequency is required
}

TEST_CASE("motion: the pose maps body to world and back, and velocity_of is the time derivative "
          "of a body point's world position") {
    Params p = Params::from_string(
        "axis: [1, 1, 0]\npoint: [0.1, 0.2, 0]\nrpm_schedule: {t: [0, 1], rpm: [10, 50]}\n"
        "velocity_schedule: {t: [0, 2], vx: [0.1, -0.1], vz: [0, 0.05]}\n"
        "oscillation: {amplitude: [0.002, 0.001, 0], frequency: 3}\n");
    const Motion m = Motion::parse(p);
    REQUIRE(m.active());
    const Vec3 b(0.13, -0.05, 0.07);
    for (Real t : {0.1, 0.7, 1.3, 2.5}) {
        const Motion::Pose q = m.at(t);
        CHECK((q.to_body(q.to_world(b)) - b).norm() < 1e-15);
        const Real h = 1e-6;
        const Vec3 fd = (m.at(t + h).to_world(b) - m.at(t - h).to_world(b)) / (2 * h);
        CHECK((fd - q.velocity_of(b)).norm() < 1e-7 * (1 + fd.norm()));
        CHECK(q.velocity_of(b).norm() <=
              m.max_speed((b - m.rotation().point()).cross(m.rotation().axis()).norm()) *
                  (1 + 1e-12));
    }
}

namespace {
/// A cylinder_shell from its keys.
struct Drum {
    PluginRegistry reg;
    ComponentPtr c;
    Geometry* g = nullptr;
    explicit Drum(const std::string& yaml) {
        reg.load(std::string(GMIX_TEST_PLUGIN_DIR) + "/libgmix_cylinder_shell.so");
        Params p = Params::from_string(yaml);
        c = reg.create(Kind::geometry, "cylinder_shell", p);
        g = static_cast<Geometry*>(c.get());
    }
    void hit(const Vec3& x, int e, Real& d, Vec3& n, Vec3& v) const {
        const Real r = 0.001;
        Index el = e;
        SphereBatch sb{1, &x, &r, &el};
        SurfaceHits h{&d, &n, &v};
        g->query(sb, h);
    }
};
} // namespace

TEST_CASE("a rotating drum: cylinder_shell's wall velocity is omega x r on the shell and both "
          "plates, its mesh turns, and a translated shell is the fixed one moved") {
    const Real R = 0.05;
    Drum d("radius: 0.05\nz_min: 0\nz_max: 0.02\nmotion: {rpm_schedule: {t: [0, 0.5], rpm: [0, "
           "30]}}\n");
    const Real t = 0.8, pi = std::numbers::pi;
    d.g->advance(t - 1e-4, 1e-4);
    const Vec3 omega(0, 0, pi); // 30 rpm
    CHECK(d.g->angular_velocity().z() == doctest::Approx(pi));
    CHECK(d.g->max_surface_speed() == doctest::Approx(pi * R));
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<Real> ua(0, 2 * pi), ur(0.3 * R, 0.99 * R), uz(0.0005, 0.0195);
    for (int trial = 0; trial < 100; ++trial) {
        const Real a = ua(rng), r = ur(rng);
        const Vec3 x(r * std::cos(a), r * std::sin(a), uz(rng));
        for (int e = 0; e < 3; ++e) {
            Real dist = 0;
            Vec3 n, v;
            d.hit(x, e, dist, n, v);
            const Vec3 q = x - 0.5 * (0.001 + dist) * n; // the contact point (mid-overlap)
            CHECK((v - omega.cross(q)).norm() < 1e-12);
            CHECK(dist == doctest::Approx(e == 0 ? R - r : e == 1 ? x.z() : 0.02 - x.z()));
        }
    }
    Mesh m0, m1;
    Drum fixed("radius: 0.05\nz_min: 0\nz_max: 0.02\n");
    fixed.g->surface_mesh(m0);
    d.g->surface_mesh(m1);
    REQUIRE(m0.vertices.size() == m1.vertices.size());
    const Real angle = pi / 4 + 0.3 * pi;
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
    for (std::size_t k = 0; k < m0.vertices.size(); ++k)
        CHECK((m1.vertices[k] - Rz * m0.vertices[k]).norm() < 1e-14);
    // translation: distances are those of the fixed shell at x - d(t), velocity d'(t) + 0
    Drum moved("radius: 0.05\nz_min: 0\nz_max: 0.02\nmotion: {oscillation: {amplitude: [0.003, "
               "0, 0.001], frequency: 2}}\n");
    const Real t2 = 0.1;
    moved.g->advance(t2, 0);
    const Real w = 4 * pi;
    const Vec3 shift = Vec3(0.003, 0, 0.001) * std::sin(w * t2),
               vel = Vec3(0.003, 0, 0.001) * w * std::cos(w * t2);
    for (int trial = 0; trial < 50; ++trial) {
        const Real a = ua(rng), r = ur(rng);
        const Vec3 x(r * std::cos(a), r * std::sin(a), uz(rng));
        for (int e = 0; e < 3; ++e) {
            Real dm = 0, df = 0;
            Vec3 nm, nf, vm, vf;
            moved.hit(x, e, dm, nm, vm);
            fixed.hit(x - shift, e, df, nf, vf);
            CHECK(dm == doctest::Approx(df).epsilon(1e-12).scale(R));
            CHECK((nm - nf).norm() < 1e-12);
            CHECK((vm - vel).norm() < 1e-15);
        }
    }
    CHECK(moved.g->max_surface_speed() == doctest::Approx(w * std::hypot(0.003, 0.001)));
    CHECK_THROWS_WITH_AS(Drum("motion: {axis: [1, 0, 0], rpm: 10}\n"),
                         doctest::Contains("turns about its own axis only"), ConfigError);
}
