// The HSBR scene: exact primitive distances against brute force, particles carried by a blade,
// restitution on the shaft, insertion to the fill target, labels, no escape.
#include <doctest/doctest.h>
#include <gmix/io/result_sink.hpp>
#include <gmix/testing/harness.hpp>

#include "engine.hpp"
#include "shapes.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <numbers>
#include <random>

using namespace gmix;

namespace {
/// Brute force: the closest of a dense sample of the surface points.
template <class Surface>
Real brute(const Vec3& p, Surface&& surf, int n, Vec3& best) {
    Real d = kInf;
    surf(n, [&](const Vec3& q) {
        const Real l = (p - q).norm();
        if (l < d) {
            d = l;
            best = q;
        }
    });
    return d;
}
} // namespace

TEST_CASE("sphere-box distance and normal against brute-force sampling (inside, outside, edges, "
          "corners)") {
    const Vec3 lo(0.01, -0.0015, 0.02), hi(0.06, 0.0015, 0.04);
    auto surface = [&](int n, auto&& f) {
        for (int a = 0; a <= n; ++a)
            for (int b = 0; b <= n; ++b) {
                const Real u = static_cast<Real>(a) / n, v = static_cast<Real>(b) / n;
                for (int k = 0; k < 3; ++k) {
                    const int i = (k + 1) % 3, j = (k + 2) % 3;
                    for (Real side : {lo[k], hi[k]}) {
                        Vec3 q;
                        q[k] = side;
                        q[i] = lo[i] + u * (hi[i] - lo[i]);
                        q[j] = lo[j] + v * (hi[j] - lo[j]);
                        f(q);
                    }
                }
            }
    };
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<Real> ux(0.0, 0.07), uy(-0.01, 0.01), uz(0.01, 0.05);
    int outside = 0, inside = 0;
    for (int t = 0; t < 400; ++t) {
        const Vec3 p(ux(rng), uy(rng), uz(rng));
        Vec3 n = Vec3::Zero(), q = Vec3::Zero();
        const Real d = shapes::box_distance(p, lo, hi, n);
        const bool in = (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
        if (in) {
            ++inside;
            Real face = kInf;
            for (int k = 0; k < 3; ++k) face = std::min({face, p[k] - lo[k], hi[k] - p[k]});
            CHECK(d == doctest::Approx(-face).epsilon(1e-12));
            // moving along n by |d| reaches the surface
            const Vec3 s = p + n * (-d);
            Vec3 n2;
            CHECK(std::fabs(shapes::box_distance(s, lo, hi, n2)) < 1e-12);
        } else {
            ++outside;
            const Real db = brute(p, surface, 120, q);
            CHECK(d <= db + 1e-12);               // the exact distance is never above a sample's
            CHECK(d >= db - 4e-4);                // and within the sample spacing
            CHECK((p - d * n - q).norm() < 6e-4); // the closest point agrees
        }
    }
    CHECK(inside > 5);
    CHECK(outside > 300);
    // edges and corners exactly
    Vec3 n = Vec3::Zero();
    CHECK(shapes::box_distance(hi + Vec3(0.003, 0.004, 0), lo, hi, n) == doctest::Approx(0.005));
    CHECK(shapes::box_distance(hi + Vec3(0.001, 0.002, 0.002), lo, hi, n) ==
          doctest::Approx(0.003));
    CHECK((n - Vec3(1, 2, 2) / 3.0).norm() < 1e-12);
}

TEST_CASE("rounded-box distance and normal against brute-force sampling of the rounded surface "
          "(faces, edge cylinders, corner spheres), and the side memory") {
    const Vec3 lo(0.01, -0.0015, 0.02), hi(0.06, 0.0015, 0.04);
    for (Real re : {0.0015, 0.0007}) {
        const Vec3 clo = lo.array() + re, chi = hi.array() - re;
        // the rounded surface itself: flat faces offset by re, quarter cylinders along the 12
        // core edges, octant spheres at the 8 core corners
        auto surface = [&](int n, auto&& f) {
            for (int a = 0; a <= n; ++a)
                for (int b = 0; b <= n; ++b) {
                    const Real u = static_cast<Real>(a) / n, v = static_cast<Real>(b) / n;
                    for (int k = 0; k < 3; ++k) {
                        const int i = (k + 1) % 3, j = (k + 2) % 3;
                        for (int sd : {-1, 1}) {
                            Vec3 q;
                            q[k] = (sd < 0 ? clo[k] : chi[k]) + sd * re;
                            q[i] = clo[i] + u * (chi[i] - clo[i]);
                            q[j] = clo[j] + v * (chi[j] - clo[j]);
                            f(q);
                            // edges along axis i at the k-face's side, both j sides
                            for (int sj : {-1, 1}) {
                                const Real ph = 0.5 * std::numbers::pi * v;
                                Vec3 e;
                                e[i] = clo[i] + u * (chi[i] - clo[i]);
                                e[k] = (sd < 0 ? clo[k] : chi[k]) + sd * re * std::cos(ph);
                                e[j] = (sj < 0 ? clo[j] : chi[j]) + sj * re * std::sin(ph);
                                f(e);
                            }
                        }
                    }
                    // corners: octant of a sphere, (u, v) as polar angles
                    const Real th = 0.5 * std::numbers::pi * u, ph = 0.5 * std::numbers::pi * v;
                    for (int c = 0; c < 8; ++c) {
                        const Vec3 sg((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
                        const Vec3 corner((c & 1) ? chi.x() : clo.x(), (c & 2) ? chi.y() : clo.y(),
                                          (c & 4) ? chi.z() : clo.z());
                        f(corner + re * Vec3(sg.x() * std::sin(th) * std::cos(ph),
                                             sg.y() * std::sin(th) * std::sin(ph),
                                             sg.z() * std::cos(th)));
                    }
                }
        };
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<Real> ux(0.0, 0.07), uy(-0.006, 0.006), uz(0.01, 0.05);
        int outside = 0, inside = 0;
        for (int t = 0; t < 300; ++t) {
            Vec3 p(ux(rng), uy(rng), uz(rng));
            if (t % 3 == 0) p = Vec3(t % 2 ? 0.062 : 0.008, uy(rng), t % 4 ? 0.042 : 0.018);
            Vec3 n = Vec3::Zero(), q = Vec3::Zero();
            const Real d = shapes::rounded_box_distance(p, lo, hi, re, n);
            CHECK(std::fabs(n.norm() - 1) < 1e-12);
            // the surface point p - d n is on the surface
            Vec3 n2;
            CHECK(std::fabs(shapes::rounded_box_distance(p - d * n, lo, hi, re, n2)) < 1e-12);
            if (d < 0) {
                ++inside;
                continue;
            }
            ++outside;
            const Real db = brute(p, surface, 80, q);
            CHECK(d <= db + 1e-12);               // never above a sample's distance
            CHECK(d >= db - 4e-4);                // within the sample spacing
            CHECK((p - d * n - q).norm() < 8e-4); // the closest point agrees
        }
        CHECK(inside > 5);
        CHECK(outside > 200);
        // sharp limit: re = 0 is the box
        const Vec3 p(0.065, 0.004, 0.045);
        Vec3 na, nb;
        CHECK(shapes::rounded_box_distance(p, lo, hi, 0, na) ==
              doctest::Approx(shapes::box_distance(p, lo, hi, nb)).epsilon(1e-14));
    }
    // side memory: a centre pushed from +y through the mid-plane of the thin axis keeps the +y
    // face, with a distance that keeps decreasing (no flip of the normal)
    Real last = kInf;
    for (Real y = 0.004; y > -0.004; y -= 1e-4) {
        Vec3 n, nf;
        const Real d = shapes::rounded_box_distance(Vec3(0.03, y, 0.03), lo, hi, 0.0015, n, 1, 1);
        shapes::rounded_box_distance(Vec3(0.03, y, 0.03), lo, hi, 0.0015, nf);
        CHECK(n.y() == 1);
        CHECK(d < last);
        CHECK(d == doctest::Approx(y - 0.0015));
        if (y < -1e-9) CHECK(nf.y() == -1); // without memory the normal flips past the middle
        last = d;
    }
}

TEST_CASE("sphere-cylinder (shaft) distance against brute force, including the rims") {
    const Real R = 0.01, z0 = 0, z1 = 0.15;
    auto surface = [&](int n, auto&& f) {
        for (int a = 0; a < 4 * n; ++a) {
            const Real th = 2 * std::numbers::pi * a / (4 * n);
            for (int b = 0; b <= 4 * n; ++b)
                f(Vec3(R * std::cos(th), R * std::sin(th), z0 + (z1 - z0) * b / (4 * n)));
            for (int b = 0; b <= n / 4; ++b)
                for (Real z : {z0, z1})
                    f(Vec3(R * b / (n / 4) * std::cos(th), R * b / (n / 4) * std::sin(th), z));
        }
    };
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<Real> u(-0.03, 0.03), uz(-0.02, 0.17);
    for (int t = 0; t < 200; ++t) {
        const Vec3 p(u(rng), u(rng), uz(rng));
        Vec3 n = Vec3::Zero(), q = Vec3::Zero();
        const Real d = shapes::cylinder_distance(p, R, z0, z1, n);
        const Real r = std::hypot(p.x(), p.y());
        if (r < R && p.z() > z0 && p.z() < z1) {
            CHECK(d == doctest::Approx(-std::min({R - r, p.z() - z0, z1 - p.z()})).epsilon(1e-12));
        } else {
            const Real db = brute(p, surface, 200, q);
            CHECK(d <= db + 1e-12);
            CHECK(d >= db - 2e-3 * R - 1e-4);
        }
    }
}

namespace {
std::string hsbr_scene(const std::string& particles, const std::string& agitator,
                       const std::string& contact, const std::string& extra = "", Real dt = 2e-5,
                       const std::string& gravity = "[0, -9.81, 0]") {
    return fmt::format(R"(
time: {{dt: {dt}, steps: 1, v_check: 0.5}}
gravity: {g}
species: [{{name: pp, density: 669}}]
particles:
{particles}
contact:
{contact}
geometry:
  - {{model: cylinder_shell, name: vessel}}
  - {{model: hsbr_agitator, name: agitator, {agitator}}}
{extra}
)",
                       fmt::arg("dt", dt), fmt::arg("g", gravity), fmt::arg("particles", particles),
                       fmt::arg("contact", contact), fmt::arg("agitator", agitator),
                       fmt::arg("extra", extra));
}
const char* kFull =
    "  - {model: hertz}\n  - {model: mindlin, mu_s: 0.8}\n  - {model: rolling, mu_r: 0.4}";
} // namespace

TEST_CASE("a particle resting on a rotating blade is carried at the blade speed") {
    // blade of position 0 at angle 0 points along +x; its top face is y = +1.5 mm
    const Real R = 2e-3, x0 = 0.04;
    testing::Harness h(hsbr_scene(
        fmt::format(
            "  - {{species: pp, placement: explicit, radius: {}, positions: [[{}, {}, 0.010]]}}", R,
            x0, 0.0015 + R - 1e-6),
        "rpm: 10", kFull));
    auto& P = h.particles();
    const Real w = 10 * 2 * std::numbers::pi / 60;
    h.scene->advance(static_cast<std::int64_t>(0.25 / h.scene->dt()));
    const Vec3 vb(-w * P.x[0].y(), w * P.x[0].x(),
                  0); // the blade's velocity at the particle centre
    INFO("particle v = " << P.v[0].transpose() << ", blade " << vb.transpose());
    CHECK((P.v[0] - vb).norm() < 0.03 * vb.norm());
    CHECK(std::hypot(P.x[0].x(), P.x[0].y()) ==
          doctest::Approx(x0).epsilon(0.01));        // did not slide off
    CHECK(std::atan2(P.x[0].y(), P.x[0].x()) > 0.2); // turned with the blade
}

TEST_CASE("side memory: a particle pressed into a turning blade to 2 R* stays on its side") {
    // blade 0 (angle 0 at t = 0, 3 mm thick, rounded) turns at 10 rpm; the particle is held in
    // the blade's frame at u = 40 mm, z = 10 mm and pressed from +v through the mid-plane until
    // the overlap is 2 R (centre 0.5 mm past the middle); the wall force always points to +v
    for (const char* edge : {"", ", blade_edge_radius: 0"}) {
        const Real R = 2e-3, w = 10 * 2 * std::numbers::pi / 60;
        testing::Harness h(hsbr_scene(
            fmt::format("  - {{species: pp, placement: explicit, radius: {}, positions: [[0.04, "
                        "0.004, 0.010]]}}",
                        R),
            fmt::format("rpm: 10{}", edge), kFull, "checks: {abort_overlap: 5.0}", 2e-5,
            "[0, 0, 0]"));
        auto& P = h.particles();
        const int n = 4000;
        Real deepest = 0;
        int wrong = 0;
        for (int k = 0; k <= n; ++k) {
            const Real t = h.scene->time() + h.scene->dt(); // the time of the next evaluation
            const Real a = w * t, c = std::cos(a), sn = std::sin(a);
            const Real v = 0.0015 + R - 2 * R * k / n; // overlap 0 ... 2R
            const Vec3 ev(-sn, c, 0);                  // the blade's +v direction
            P.x[0] = Vec3(c * 0.04, sn * 0.04, 0.010) + v * ev;
            P.v[0] = Vec3(-w * P.x[0].y(), w * P.x[0].x(), 0);
            h.scene->advance(1);
            const Real delta = 0.0015 + R - v;
            if (delta > 1e-4) {
                wrong += P.f[0].dot(ev) <= 0;
                deepest = std::max(deepest, delta / R);
            }
        }
        INFO("edge" << edge << ": deepest " << deepest << " R*");
        CHECK(deepest > 1.99);
        CHECK(wrong == 0);
    }
}

namespace {
/// A point of the path that goes once around the tip of a blade of half-thickness h with tip
/// radius u_tip at a distance rho from the sharp box, in the blade frame (u radial, v
/// tangential): from (u_tip - len, h + rho) out to the tip, around both tip corners, across the
/// tip face and back in to (u_tip - len, -h - rho). s in [0, 1] along the path's length.
std::pair<Real, Real> around_tip(Real s, Real u_tip, Real h, Real rho, Real len) {
    const Real arc = 0.5 * std::numbers::pi * rho, total = 2 * len + 2 * arc + 2 * h;
    Real l = s * total;
    if (l <= len) return {u_tip - len + l, h + rho};
    l -= len;
    if (l <= arc) {
        const Real a = l / rho; // around the corner (u_tip, h) from +v to +u
        return {u_tip + rho * std::sin(a), h + rho * std::cos(a)};
    }
    l -= arc;
    if (l <= 2 * h) return {u_tip + rho, h - l};
    l -= 2 * h;
    if (l <= arc) {
        const Real a = l / rho; // around the corner (u_tip, -h) from +u to -v
        return {u_tip + rho * std::cos(a), -h - rho * std::sin(a)};
    }
    l -= arc;
    return {u_tip - l, -h - rho};
}
} // namespace

TEST_CASE("side memory follows a particle around a blade tip: the overlap is the geometric one") {
    // blade 0 turns at 10 rpm; the particle is carried in the blade's frame around its tip at
    // 0.8 R from the sharp box, in contact all the way (overlap 0.2 R), and back in along the
    // far face. A remembered side that does not follow it would put the centre behind the blade
    // on the last leg (overlap R + thickness + 0.8 R = 3.3 R) and throw it through the blade.
    const Real R = 2e-3, w = 10 * 2 * std::numbers::pi / 60, h = 0.0015, u_tip = 0.053;
    for (const char* edge : {", blade_edge_radius: 0", ""}) {
        testing::Harness h2(hsbr_scene(
            fmt::format("  - {{species: pp, placement: explicit, radius: {}, positions: [[0.045, "
                        "0.005, 0.010]]}}",
                        R),
            fmt::format("rpm: 10{}", edge), kFull, "checks: {abort_overlap: 5.0}", 2e-5,
            "[0, 0, 0]"));
        auto& P = h2.particles();
        const int n = 6000;
        int wrong = 0; // force on the last leg not pointing away from the blade (-v)
        for (int k = 0; k <= n; ++k) {
            const Real t = h2.scene->time() + h2.scene->dt();
            const Real a = w * t, c = std::cos(a), sn = std::sin(a);
            const auto [u, v] = around_tip(static_cast<Real>(k) / n, u_tip, h, 0.8 * R, 3 * R);
            const Vec3 eu(c, sn, 0), ev(-sn, c, 0);
            P.x[0] = u * eu + v * ev + Vec3(0, 0, 0.010);
            P.v[0] = Vec3(-w * P.x[0].y(), w * P.x[0].x(), 0);
            h2.scene->advance(1);
            if (k > n - n / 10) wrong += P.f[0].dot(ev) >= 0;
        }
        const Real deepest = h2.scene->max_overlap_ratio();
        INFO("edge" << std::string(edge) << ": deepest " << deepest << " R*");
        // both blades: 0.2 R on the straight legs (the rounded tip lies inside the sharp one),
        // within 1 %: the integrator moves the prescribed centre during the step it is measured
        CHECK(deepest == doctest::Approx(0.2).epsilon(0.01));
        CHECK(wrong == 0);
    }
}

TEST_CASE("a jammed stack in a pinch gap: 1e5 steps never lose a particle or leave one behind a "
          "blade") {
    // 60 particles of 5 mm in a 7.5 mm tip gap (1.5 d: a pinch band) stirred at 60 rpm
    const Real R = 2.5e-3, L = 0.15, Rv = 0.067;
    testing::Harness h(hsbr_scene(
        fmt::format("  - {{species: pp, count: 60, radius: {}, region: {{min: [-0.012, 0.035, "
                    "0.005], max: [0.012, 0.0615, 0.145]}}}}",
                    R),
        "rpm: 60, tip_clearance: 0.0075, theta0_deg: 45, gap_check: off", kFull,
        "checks: {abort_overlap: 5.0, max_speed_factor: 200}", 2e-5));
    auto& P = h.particles();
    REQUIRE(P.size() == 60);
    const auto& G = h.scene->geometries();
    int lost = 0, behind = 0;
    for (int round = 0; round < 100; ++round) {
        h.scene->advance(1000);
        for (std::size_t a = 0; a < P.size(); ++a) {
            const Vec3& x = P.x[a];
            lost += !(std::hypot(x.x(), x.y()) < Rv && x.z() > 0 && x.z() < L);
            // the agitator's own distance without memory: a centre inside a blade is negative
            std::vector<Real> d(static_cast<std::size_t>(G[1]->elements()));
            std::vector<Vec3> nn(d.size()), vv(d.size());
            std::vector<Vec3> xs(d.size(), x);
            std::vector<Real> rs(d.size(), R);
            std::vector<Index> el(d.size());
            for (std::size_t e = 0; e < el.size(); ++e) el[e] = static_cast<Index>(e);
            SphereBatch sb{d.size(), xs.data(), rs.data(), el.data()};
            SurfaceHits hits{d.data(), nn.data(), vv.data()};
            G[1]->query(sb, hits);
            for (Real di : d) behind += di < 0;
        }
    }
    MESSAGE("jammed stack: max overlap " << h.scene->max_overlap_ratio() << " R* over 1e5 steps");
    CHECK(lost == 0);
    CHECK(behind == 0);
    CHECK(h.scene->max_overlap_ratio() > 0.1); // it did jam
}

TEST_CASE("a jammed stack at a sharp blade tip goes no deeper and no faster than at a rounded "
          "one") {
    // the peers' geometry: a 4 mm tip gap (a pinch band for 3 mm particles), 60 rpm; 150
    // particles of 3 mm poured onto the top of the turning agitator, 4e4 steps (0.8 s, most of
    // a revolution), into a bed on the bottom of the shell that the tips sweep. Sharp blades with
    // side memory against the rounded default; speeds after the first 0.1 s (the pour).
    const Real R = 1.5e-3, Rv = 0.067, L = 0.15;
    Real deep[2] = {0, 0}, fast[2] = {0, 0};
    int lost[2] = {0, 0};
    for (int sharp = 0; sharp < 2; ++sharp) {
        testing::Harness h(hsbr_scene(
            fmt::format(
                "  - {{species: pp, count: 150, radius: {}, region: {{min: [-0.03, -0.0655, "
                "0.005], max: [0.03, -0.05, 0.145]}}}}",
                R),
            fmt::format("rpm: 60, tip_clearance: 0.004, theta0_deg: 45, gap_check: off{}",
                        sharp ? ", blade_edge_radius: 0" : ""),
            kFull, "checks: {abort_overlap: 5.0, max_speed_factor: 200}", 2e-5));
        auto& P = h.particles();
        REQUIRE(P.size() == 150);
        for (int round = 0; round < 40; ++round) {
            h.scene->advance(1000);
            for (std::size_t a = 0; a < P.size() && round >= 5; ++a)
                fast[sharp] = std::max(fast[sharp], P.v[a].norm());
        }
        for (std::size_t a = 0; a < P.size(); ++a) {
            const Vec3& x = P.x[a];
            lost[sharp] += !(std::hypot(x.x(), x.y()) < Rv && x.z() > 0 && x.z() < L);
        }
        deep[sharp] = h.scene->max_overlap_ratio();
    }
    const Real tip = 60 * 2 * std::numbers::pi / 60 * (Rv - 0.004); // 0.40 m/s
    MESSAGE("tip jam: rounded " << deep[0] << " R*, " << fast[0] << " m/s; sharp " << deep[1]
                                << " R*, " << fast[1] << " m/s; tip speed " << tip << " m/s");
    CHECK(lost[0] == 0);
    CHECK(lost[1] == 0);
    CHECK(deep[0] > 0.1); // it did jam
    CHECK(deep[1] <= deep[0] + 0.25);
    CHECK(fast[1] <= 1.25 * std::max(fast[0], tip));
}

TEST_CASE("the gap check lists every gap of the scene from the actual blades") {
    const std::string parts =
        "  - {species: pp, placement: explicit, radius: 2.5e-3, positions: [[0, 0.03, 0.075]]}";
    {
        // defaults: tip gap 14 mm >= 2 d_max, end gaps 0.8 mm < d_min: nothing in a band
        testing::Harness h(hsbr_scene(parts, "rpm: 10, gap_check: error", kFull));
        const std::string r = h.scene->composition_report();
        CHECK(r.find("tip to shell (blade 0): 0.014 m (>= 2 d_max") != std::string::npos);
        CHECK(r.find("end plate z = 0 to the first blade: 0.0008 m (below d_min") !=
              std::string::npos);
        CHECK(r.find("PINCH BAND") == std::string::npos);
    }
    // a blade table with a 4 mm tip gap (r_out 63 mm in a 67 mm shell): the gap is the table's
    bool threw = false;
    try {
        testing::Harness h(hsbr_scene(
            "  - {species: pp, placement: explicit, radius: 1.5e-3, positions: [[0, 0.03, "
            "0.075]]}",
            "rpm: 10, gap_check: error, blades: [{z: [0.01, 0.03], angle_deg: 0, r_out: 0.063}]",
            kFull));
    } catch (const ConfigError& e) {
        threw = std::string(e.what()).find("tip to shell (blade 0)' of 0.004 m lies in the pinch "
                                           "band") != std::string::npos;
        MESSAGE(std::string(e.what()));
    }
    CHECK(threw);
    // warn (the default) lists the band in the report and runs
    testing::Harness h(hsbr_scene(parts, "rpm: 10, tip_clearance: 0.007, end_gap: 0.0025", kFull));
    const std::string r = h.scene->composition_report();
    CHECK(r.find("tip to shell (blade 0): 0.007 m -- PINCH BAND: radii 0.0025-0.0025 m") !=
          std::string::npos);
    CHECK(r.find("end plate z = 0 to the first blade: 0.0025 m (below d_min") != std::string::npos);
}

TEST_CASE("bad agitator input and wrong cross-references are refused before the run") {
    const std::string parts =
        "  - {species: pp, placement: explicit, radius: 2.5e-3, positions: [[0, 0.03, 0.075]]}";
    auto error = [&](const std::string& agitator, const std::string& extra = "") {
        try {
            testing::Harness h(hsbr_scene(parts, agitator, kFull, extra));
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK(error("rotation_sign: 0").find("'rotation_sign'") != std::string::npos);
    CHECK(error("blade_widths: []").find("'blade_widths'") != std::string::npos);
    CHECK(error("blades: [{z: [0.01, 0.03], angle_deg: 0, r_in: 0.05, r_out: 0.04}]")
              .find("r_in = 0.05 m is not below r_out = 0.04 m") != std::string::npos);
    CHECK(error("blades: [{z: [0.01, 0.03], angle_deg: 0, r_out: 0.07}]")
              .find("reaches beyond the vessel radius") != std::string::npos);
    CHECK(error("blades: [{z: [0.01, 0.03], angle_deg: 0}, {z: [0.02, 0.04], angle_deg: 0}]")
              .find("blades[0] and blades[1] overlap") != std::string::npos);
    CHECK(error("rpm: 10", "observers: [{model: power_draw, geometry: agitatorr}]")
              .find("no 'agitatorr' geometry (geometries: vessel, agitator)") != std::string::npos);
    CHECK(error("rpm: 10", "observers: [{model: h5md_writer, file: ''}]").find("'file'") !=
          std::string::npos);
    CHECK(error("rpm: 10", "observers: [{model: lacey, name: lz, label_source: axial_split}, "
                           "{model: diffusion_model, lacey: lacey_axial}]")
              .find("'lacey: lacey_axial' names no lacey observer (lacey observers: lz)") !=
          std::string::npos);
    CHECK(error("rpm: 10", "observers: [{model: diffusion_model, lacey: lz}, {model: lacey, name: "
                           "lz, label_source: axial_split}]")
              .find("is listed after diffusion_model") != std::string::npos);
    CHECK(error("rpm: 10", "observers: [{model: lacey, name: lz, label_source: axial_split}, "
                           "{model: diffusion_model, lacey: lz, dispersion: [nope]}]")
              .find("'dispersion' names 'nope'") != std::string::npos);
    CHECK(error("rpm: 10", "observers: [{model: lacey, name: lz, label_source: axial_split}, "
                           "{model: diffusion_model, lacey: lz}, {model: power_draw}]")
              .empty());
}

TEST_CASE("a particle dropped on the shaft bounces with the configured restitution") {
    // position 1 (z 20-40 mm) has its blades at 180 and 270 degrees: the top of the shaft is free
    const Real R = 2e-3, v = 0.3;
    const Real dt = 5e-6;
    testing::Harness h(hsbr_scene(
        fmt::format(
            "  - {{species: pp, placement: explicit, radius: {}, positions: [[0, {}, 0.03]], "
            "velocities: [[0, {}, 0]]}}",
            R, 0.01 + R + 1e-5, -v),
        "rpm: 0", "  - {model: hertz, restitution: 0.5}", "", dt, "[0, 0, 0]"));
    auto& P = h.particles();
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
        h.scene->advance(1);
        const bool touching = P.x[0].y() < 0.01 + R;
        touched |= touching;
        if (touched && !touching) break;
    }
    REQUIRE(touched);
    MESSAGE("rebound on the shaft: e_eff = " << P.v[0].y() / v);
    CHECK(P.v[0].y() / v == doctest::Approx(0.5).epsilon(0.01));
}

TEST_CASE("a short HSBR run: the fill target is inserted, nothing escapes, labels split the mass") {
    const std::string out = (std::filesystem::temp_directory_path() / "gmix_hsbr_test").string();
    std::filesystem::remove_all(out);
    const Real target = 0.03; // kg
    const std::string parts =
        fmt::format("  - {{species: pp, mass: {}, radius: {{psd: {{d: [506.0e-6, 712.7e-6, "
                    "904.6e-6, 1123.0e-6, 1345.0e-6], "
                    "Q3: [0.10, 0.25, 0.50, 0.75, 0.90], size_scale: 5, lower_tail: clip}}}}, "
                    "region: {{min: [-0.067, -0.067, 0.0], max: [0.067, 0.067, 0.15], "
                    "cylinder_radius: 0.067}}, "
                    "insert: {{interval: 0.01, duration: 0.2, fill_floor: true, fill_radius: "
                    "0.067, fill_length: 0.15, wall_margin: 0.0015, max_drop_height: 0.02}}}}",
                    target);
    const std::string obs =
        "observers:\n"
        "  - {model: lacey, name: ax, label_source: axial_split, t_label: 0.5, interval: 0.05}\n"
        "  - {model: lacey, name: rad, mode: cross_section, label_source: radial_split, t_label: "
        "0.5, interval: 0.05}\n"
        "  - {model: power_draw, interval: 0.01}\n"
        "checks: {abort_overlap: 3.0}\n"; // tip-edge pinches: see docs/hsbr.md
    testing::Harness h(
        // a shallow bed: the blades reach it with the 7 mm tip gap (a pinch band here, warned)
        hsbr_scene(parts, "rpm: 40, tip_clearance: 0.007",
                   "  - {model: hertz}\n  - {model: mindlin}", obs, 3.5e-5),
        {}, {"time.steps=23000"}, true, out);
    CHECK(h.scene->composition_report().find("rolling_spring") ==
          std::string::npos); // no rolling composed
    {
        // the first batch: no overlap with each other or with the walls at insertion
        h.scene->advance(1);
        const auto& P0 = h.particles();
        REQUIRE(P0.size() > 50);
        Real worst = kInf;
        for (std::size_t a = 0; a < P0.size(); ++a) {
            for (std::size_t b = a + 1; b < P0.size(); ++b)
                worst = std::min(worst, ((P0.x[a] - P0.x[b]).norm() - P0.radius[a] - P0.radius[b]) /
                                            P0.radius[a]);
            worst = std::min(worst, (0.067 - std::hypot(P0.x[a].x(), P0.x[a].y()) - P0.radius[a]) /
                                        P0.radius[a]);
        }
        MESSAGE("first batch: " << P0.size() << " particles, smallest gap " << worst << " R");
        CHECK(worst > -1e-3); // at most 0.1 % of a radius after one step from rest
    }
    h.scene->run();
    const auto& P = h.particles();
    Real mass = 0, mmax = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        mass += P.mass[a];
        mmax = std::max(mmax, P.mass[a]);
        CHECK(std::hypot(P.x[a].x(), P.x[a].y()) < 0.067);
        CHECK(P.x[a].z() > 0);
        CHECK(P.x[a].z() < 0.15);
    }
    MESSAGE(fmt::format("inserted {} particles, {:.6f} kg (target {} kg, largest particle {:.3g} "
                        "kg), max overlap {:.3f} R*",
                        P.size(), mass, target, mmax, h.scene->max_overlap_ratio()));
    CHECK(std::fabs(mass - target) <= mmax);
    CHECK(h.scene->max_overlap_ratio() < 3.0);
    const std::string f = out + "/results.h5";
    const Real fr = read_attr_real(f, "/observers/rad", "label_red_mass_fraction");
    CHECK(std::fabs(fr - 0.5) <= mmax / mass);
    const Real fa = read_attr_real(f, "/observers/ax", "label_red_mass_fraction");
    CHECK(fa > 0.3);
    CHECK(fa < 0.7);
    CHECK(read_attr_real(f, "/observers/rad", "label_split") > 0.01);
    const auto tq = read_dataset(f, "/observers/power_draw/shaft_torque");
    CHECK(tq.size() > 50);
    Real sum = 0;
    for (std::size_t k = tq.size() / 2; k < tq.size(); ++k) sum += tq[k];
    CHECK(sum > 0); // the motor works against the bed
    std::filesystem::remove_all(out);
}

TEST_CASE(
    "packing_fraction: a simple cubic lattice in a cylinder has phi = pi/6 (a/2r)^3 in the core") {
    const std::string out = (std::filesystem::temp_directory_path() / "gmix_packing_test").string();
    std::filesystem::remove_all(out);
    const Real r = 1e-3, a = 2.05e-3, R = 0.03, H = 0.06;
    std::string pos;
    int n = 0;
    for (Real z = r; z <= H - r; z += a)
        for (Real y = -R + r; y <= R - r; y += a)
            for (Real x = -R + r; x <= R - r; x += a)
                if (std::hypot(x, y) <= R - r) {
                    pos += fmt::format("{}[{:.9g}, {:.9g}, {:.9g}]", n ? ", " : "", x, y, z);
                    ++n;
                }
    testing::Harness h(fmt::format(R"(
time: {{dt: 1.0e-5, steps: 0}}
gravity: [0, 0, 0]
species: [{{name: pp, density: 700}}]
particles:
  - {{species: pp, radius: {}, placement: explicit, positions: [{}]}}
observers:
  - {{model: packing_fraction, cylinder_radius: {}, margin: 0.006, bulk_density: 368}}
)",
                                   r, pos, R),
                       {}, {}, true, out);
    h.scene->run();
    const Real phi = read_attr_real(out + "/results.h5", "/observers/packing_fraction", "phi");
    const Real expect = std::numbers::pi / 6 * std::pow(2 * r / a, 3);
    MESSAGE("lattice core phi = " << phi << " (analytic " << expect << ", " << n << " spheres)");
    CHECK(phi == doctest::Approx(expect).epsilon(0.03));
    CHECK(read_attr_real(out + "/results.h5", "/observers/packing_fraction",
                         "rho_p_for_bulk_density") == doctest::Approx(368 / phi).epsilon(1e-12));
    std::filesystem::remove_all(out);
}

TEST_CASE("wall candidates culled by the blades' bounding boxes equal the full query, at every "
          "angle") {
    // 20 000 random particles in the vessel, the agitator at 12 angles: the candidate keys with
    // bounding-box culling are exactly those of querying every particle against every element
    testing::Harness h(R"(
time: {dt: 1.0e-5, steps: 1}
gravity: [0, 0, 0]
species: [{name: pp, density: 650}]
particles:
  - {species: pp, placement: explicit, radius: 0.001, positions: [[0.05, -0.03, 0.07]]}
contact: [{model: hertz}]
geometry:
  - {model: hsbr_agitator, name: agitator, rpm: 40}
)");
    Geometry* agitator = h.scene->geometries().at(0);
    std::vector<Geometry*> G{agitator};
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<Real> u(-0.067, 0.067), uz(0.0, 0.15), ur(0.0006, 0.002);
    ParticleStore P;
    P.resize(20000);
    for (std::size_t a = 0; a < P.size(); ++a) {
        P.id[a] = static_cast<std::int64_t>(a);
        do P.x[a] = Vec3(u(rng), u(rng), uz(rng));
        while (P.x[a].head<2>().norm() > 0.067);
        P.radius[a] = ur(rng);
        P.mass[a] = 1;
    }
    std::size_t total = 0;
    for (int k = 0; k < 12; ++k) {
        agitator->advance(0.1 * k, 0.0); // 0.1 s steps: 24 degrees at 40 rpm
        ContactEngine full, culled;
        full.skin = culled.skin = 0.0005;
        full.use_bounds = false;
        ContactStore a, b;
        full.rebuild_walls(P, G, 0.1 * k, a);
        culled.rebuild_walls(P, G, 0.1 * k, b);
        CHECK(a.key == b.key);
        CHECK(a.size() > 100);
        total += a.size();
    }
    MESSAGE("wall candidates over 12 angles: " << total);
}

TEST_CASE("the agitator's rotation as a motion: the shorthand is a ramp, a schedule turns by its "
          "integral, motions it cannot do are refused") {
    auto scene = [](const std::string& agitator) {
        return fmt::format(R"(
time: {{dt: 1.0e-5, steps: 1}}
gravity: [0, 0, 0]
species: [{{name: pp, density: 650}}]
particles:
  - {{species: pp, placement: explicit, radius: 0.001, positions: [[0.05, -0.03, 0.07]]}}
contact: [{{model: hertz}}]
geometry:
  - {{model: hsbr_agitator, name: agitator, {}}}
)",
                           agitator);
    };
    // 200 spheres near the blades, queried against every element at several times
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<Real> u(-0.06, 0.06), uz(0.0, 0.15);
    const Index ne = 15;
    std::vector<Vec3> x;
    std::vector<Real> r;
    std::vector<Index> el;
    for (int k = 0; k < 200; ++k)
        for (Index e = 0; e < ne; ++e) {
            x.emplace_back(u(rng), u(rng), uz(rng));
            r.push_back(0.002);
            el.push_back(e);
        }
    struct Hits {
        std::vector<Real> d;
        std::vector<Vec3> n, v;
        Vec3 w;
    };
    auto query = [&](Geometry& g, Real t) {
        g.advance(t, 0.0);
        Hits out{std::vector<Real>(x.size()), std::vector<Vec3>(x.size()),
                 std::vector<Vec3>(x.size()), g.angular_velocity()};
        SphereBatch s{x.size(), x.data(), r.data(), el.data()};
        SurfaceHits h{out.d.data(), out.n.data(), out.v.data()};
        g.query(s, h);
        return out;
    };
    testing::Harness a(scene("rpm: 40, rotation_sign: -1, start_time: 0.2, spin_up: 0.3"));
    testing::Harness b(scene("motion: {rpm: -40, start_time: 0.2, spin_up: 0.3}"));
    Geometry& ga = *a.scene->geometries().at(0);
    Geometry& gb = *b.scene->geometries().at(0);
    CHECK(ga.max_surface_speed() == gb.max_surface_speed());
    CHECK(ga.max_surface_speed() ==
          doctest::Approx(40 * 2 * std::numbers::pi / 60 * 0.053)); // tip 67 - 14 mm
    for (Real t : {0.0, 0.1, 0.25, 0.5, 0.51, 3.7}) {
        const Hits ha = query(ga, t), hb = query(gb, t);
        CHECK(ha.d == hb.d); // the same ramp: bitwise equal
        CHECK(ha.n == hb.n);
        CHECK(ha.v == hb.v);
        CHECK(ha.w == hb.w);
    }
    CHECK(query(ga, 0.35).w.z() == doctest::Approx(-40 * 2 * std::numbers::pi / 60 * 0.5));
    // a schedule 0 -> 60 rpm over 1 s turns by pi at t = 1 s: a ramp from 0 over 1 s at 60 rpm
    testing::Harness c(scene("motion: {rpm_schedule: {t: [0, 1], rpm: [0, 60]}}"));
    testing::Harness d(scene("rpm: 60, spin_up: 1"));
    for (Real t : {0.4, 1.0, 2.5}) {
        const Hits hc = query(*c.scene->geometries().at(0), t),
                   hd = query(*d.scene->geometries().at(0), t);
        for (std::size_t k = 0; k < x.size(); ++k) {
            CHECK(hc.d[k] == doctest::Approx(hd.d[k]).epsilon(1e-12).scale(1e-3));
            CHECK((hc.v[k] - hd.v[k]).norm() < 1e-12);
        }
        CHECK(hc.w.z() == doctest::Approx(hd.w.z()).epsilon(1e-14));
    }
    auto error = [&](const std::string& agitator) {
        try {
            testing::Harness h(scene(agitator));
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK(error("rpm: 40, motion: {rpm: 40}").find("'rpm'") != std::string::npos);
    CHECK(error("motion: {rpm: 40, axis: [1, 0, 0]}").find("'axis'") != std::string::npos);
    CHECK(error("motion: {rpm: 40, point: [0.01, 0, 0]}").find("'point'") != std::string::npos);
    CHECK(error("motion: {rpm: 40, oscillation: {amplitude: [0, 0, 0.01], frequency: 1}}")
              .find("does not translate") != std::string::npos);
    CHECK(error("motion: {spin_up: 1}").find("'spin_up'") != std::string::npos);
    CHECK(error("motion: {rpm: 10, rpm_schedule: {t: [0], rpm: [10]}}").find("not both") !=
          std::string::npos);
}
