// The angle-of-repose observers on beds of known slope built by placement: a lattice heap cut to
// a cone of 25, 32 and 40 degrees, and a drum bed cut to a plane surface of 20 and 35 degrees.
// The measured angle must come within 1.5 degrees of the cut (the lattice spacing 2.02 r makes
// the surface a staircase; the fit reads its slope, not its steps).
#include <doctest/doctest.h>
#include <gmix/io/result_sink.hpp>
#include <gmix/testing/harness.hpp>

#include "surface.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

using namespace gmix;

namespace {
constexpr Real kR = 1.0e-3; // particle radius (m)
constexpr Real kA = 2.02 * kR;

Real rad(Real deg) {
    return deg * std::numbers::pi / 180;
}

/// A cubic lattice on the floor z = 0, kept below the cone z + r <= H - tan(theta) rho.
std::string heap_positions(Real theta_deg, Real H, int& n) {
    std::string s;
    const Real t = std::tan(rad(theta_deg)), foot = H / t;
    const int m = static_cast<int>(foot / kA) + 1;
    n = 0;
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j)
            for (int k = 0;; ++k) {
                const Real x = i * kA, y = j * kA, z = 1.01 * kR + k * kA;
                if (z + kR > H - t * std::hypot(x, y)) break;
                s += fmt::format("{}[{:.6g}, {:.6g}, {:.6g}]", n++ ? ", " : "", x, y, z);
            }
    return s;
}

/// A drum of radius R about z (gravity -y): the lattice inside the drum below the plane
/// y + r <= c - tan(alpha) x (the surface rising towards -x).
std::string drum_positions(Real alpha_deg, Real R, Real c, int& n) {
    std::string s;
    const Real t = std::tan(rad(alpha_deg));
    const int m = static_cast<int>(R / kA) + 1;
    n = 0;
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j)
            for (int k = 0; k < 3; ++k) {
                const Real x = i * kA, y = j * kA, z = kR + k * kA;
                if (std::hypot(x, y) > R - kR || y + kR > c - t * x) continue;
                s += fmt::format("{}[{:.6g}, {:.6g}, {:.6g}]", n++ ? ", " : "", x, y, z);
            }
    return s;
}

std::string scene(const std::string& gravity, const std::string& positions,
                  const std::string& observer) {
    return fmt::format(R"(time: {{dt: 1.0e-6, steps: 1}}
gravity: {}
species: [{{name: pp, density: 1000}}]
particles:
  - {{species: pp, placement: explicit, radius: {}, positions: [{}]}}
contact: {{model: linear_spring_dashpot, kn: 2000}}
observers:
  - {}
)",
                       gravity, kR, positions, observer);
}

std::string out_dir(const char* name) {
    const auto d = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(d);
    return d.string();
}
} // namespace

TEST_CASE("the line fit recovers a slope and its error; the surface keeps the top of each bin") {
    std::vector<Real> s, top;
    for (int i = 0; i < 50; ++i) {
        s.push_back(0.001 * i);
        top.push_back(0.2 - 0.5 * 0.001 * i);
        s.push_back(0.001 * i); // a lower particle in the same bin: not the surface
        top.push_back(0.1);
    }
    const auto pts = repose::surface(s, top, 0.001);
    REQUIRE(pts.size() == 50);
    CHECK(pts[10].top == doctest::Approx(0.2 - 0.005));
    const auto f = repose::fit_line(pts, [](const repose::SurfacePoint&) { return true; });
    CHECK(f.b == doctest::Approx(-0.5).epsilon(1e-12));
    CHECK(f.sigma_b < 1e-10); // exact line: no residual
    CHECK(std::fabs(f.angle_deg()) == doctest::Approx(26.565).epsilon(1e-4));
    // fewer than 3 points: no fit
    CHECK(std::isnan(
        repose::fit_line(pts, [](const repose::SurfacePoint& p) { return p.s < 0.0015; }).b));
}

TEST_CASE("heap_angle reads the cone angle of lattice heaps of 25, 32 and 40 degrees") {
    for (Real theta : {25.0, 32.0, 40.0}) {
        int n = 0;
        const std::string pos = heap_positions(theta, 0.02, n);
        const std::string out = out_dir("gmix_repose_heap");
        testing::Harness h(scene("[0, 0, -9.81]", pos, "{model: heap_angle, name: heap}"), {}, {},
                           true, out);
        h.scene->run();
        const std::string f = out + "/results.h5";
        const Real a = read_attr_real(f, "/observers/heap", "angle_deg");
        const Real sd = read_attr_real(f, "/observers/heap", "sd_deg");
        MESSAGE(fmt::format("cone {} deg, {} particles: heap_angle {:.3f} deg, sd {:.3f}", theta, n,
                            a, sd));
        CHECK(std::fabs(a - theta) < 1.5);
        CHECK(read_attr_real(f, "/observers/heap", "sectors_fitted") == 8);
        CHECK(sd < 1.5);
        CHECK(read_attr_real(f, "/observers/heap", "height") == doctest::Approx(0.02).epsilon(0.1));
        std::filesystem::remove_all(out);
    }
}

TEST_CASE("heap_angle follows gravity: a heap standing on a wall x = 0 (gravity -x)") {
    int n = 0;
    const std::string pos = heap_positions(30.0, 0.02, n);
    // swap x and z of every centre: the cone's axis becomes x
    std::string swapped;
    std::size_t i = 0;
    while ((i = pos.find('[', i)) != std::string::npos) {
        const std::size_t j = pos.find(']', i);
        Real x = 0, y = 0, z = 0;
        std::sscanf(pos.substr(i + 1, j - i - 1).c_str(), "%lf, %lf, %lf", &x, &y, &z);
        swapped += fmt::format("{}[{:.6g}, {:.6g}, {:.6g}]", swapped.empty() ? "" : ", ", z, y, x);
        i = j;
    }
    const std::string out = out_dir("gmix_repose_heap_x");
    testing::Harness h(scene("[-9.81, 0, 0]", swapped, "{model: heap_angle, name: heap}"), {}, {},
                       true, out);
    h.scene->run();
    const Real a = read_attr_real(out + "/results.h5", "/observers/heap", "angle_deg");
    CHECK(std::fabs(a - 30.0) < 1.5);
    std::filesystem::remove_all(out);
}

TEST_CASE("drum_angle reads the surface angle of a drum bed cut at 20 and 35 degrees") {
    for (Real alpha : {20.0, 35.0}) {
        int n = 0;
        const std::string pos = drum_positions(alpha, 0.04, -0.005, n);
        const std::string out = out_dir("gmix_repose_drum");
        testing::Harness h(scene("[0, -9.81, 0]", pos,
                                 "{model: drum_angle, name: drum, axis: [0, 0, 1], every: 1}"),
                           {}, {}, true, out);
        h.scene->run();
        const std::string f = out + "/results.h5";
        const Real a = read_attr_real(f, "/observers/drum", "angle_deg");
        MESSAGE(fmt::format("surface {} deg, {} particles: drum_angle {:.3f} deg", alpha, n, a));
        CHECK(std::fabs(a - alpha) < 1.5);
        CHECK(read_attr_real(f, "/observers/drum", "samples") == 2); // the start and the end
        std::filesystem::remove_all(out);
    }
    // samples before average_from do not count (the schedule itself starts at t = 0)
    int n = 0;
    const std::string out = out_dir("gmix_repose_drum_from");
    testing::Harness h(scene("[0, -9.81, 0]", drum_positions(30.0, 0.04, -0.005, n),
                             "{model: drum_angle, name: drum, every: 1, average_from: 5.0e-7}"),
                       {}, {}, true, out);
    h.scene->run();
    CHECK(read_attr_real(out + "/results.h5", "/observers/drum", "samples") == 1);
    std::filesystem::remove_all(out);
}

TEST_CASE("bad fit ranges are refused with the key named") {
    int n = 0;
    const std::string pos = heap_positions(30.0, 0.01, n);
    std::string msg;
    try {
        testing::Harness h(
            scene("[0, 0, -9.81]", pos, "{model: heap_angle, fit_range: [0.8, 0.2]}"));
    } catch (const ConfigError& e) {
        msg = e.what();
    }
    CHECK(msg.find("fit_range") != std::string::npos);
    CHECK(msg.find("0 <= lo < hi <= 1") != std::string::npos);
}

TEST_CASE("an open cylinder_shell ends at its rim: a lifted cup releases the bed below it") {
    // shell R = 20 mm from z = 10 mm up, no plates; spheres of radius 1 mm below its lower end
    auto run = [](Real r, Real z) {
        testing::Harness h(fmt::format(R"(time: {{dt: 1.0e-6, steps: 1}}
gravity: [0, 0, 0]
species: [{{name: pp, density: 1000}}]
particles:
  - {{species: pp, placement: explicit, radius: 1.0e-3, positions: [[{}, 0, {}]]}}
contact: {{model: linear_spring_dashpot, kn: 2000, mu_s: 0}}
geometry:
  - {{model: cylinder_shell, name: cup, radius: 0.02, z_min: 0.01, z_max: 0.05, end_plates: false}}
)",
                                       r, z));
        h.scene->advance(1);
        return h.particles().v[0];
    };
    // 0.5 mm inside the shell's radius but 5 mm below the rim: no contact (an endless tube
    // would push it inwards)
    const Vec3 free = run(0.0195, 0.005);
    CHECK(free.norm() == 0);
    // 0.3 mm inside and 0.5 mm below the rim: pushed away from the rim point, inwards and down
    const Vec3 rim = run(0.0197, 0.0095);
    CHECK(rim.x() < 0);
    CHECK(rim.z() < 0);
    CHECK(rim.z() / rim.x() == doctest::Approx(0.5 / 0.3).epsilon(1e-3));
    // inside the length the shell acts as before: radially inwards only
    const Vec3 side = run(0.0195, 0.03);
    CHECK(side.x() < 0);
    CHECK(side.z() == 0);
}
