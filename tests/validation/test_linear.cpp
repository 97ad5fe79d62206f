

// Physics with the linear spring-dashpot model against analytic answers.
#include <doctest/doctest.h>
#include <gmix/testing/harness.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>

using namespace gmix;

namespace {
constexpr Real kPi = std::numbers::pi;

Real mass_of(Real r, Real rho) {
    return 4.0 / 3.0 * kPi * rho * r * r * r;
}

/// Collision time of the linear law for effective mass ms: pi / sqrt(k/m* - (gamma/2m*)^2).
Real t_collision(Real kn, Real ms, Real e) {
    const Real beta = restitution_beta(e);
    return kPi / (std::sqrt(kn / ms) * std::sqrt(1 - beta * beta));
}

/// Two spheres approach head-on (no gravity); returns relative rebound / approach speed.
Real pp_restitution(Real e, Real rho_b, int steps_per_collision) {
    const Real r = 1e-3, kn = 1e4, v0 = 0.2;
    const Real ma = mass_of(r, 1000), mb = mass_of(r, rho_b);
    const Real ms = ma * mb / (ma + mb);
    const Real dt = t_collision(kn, ms, e) / steps_per_collision;
    const std::string y =
        fmt::format(R"(
time: {{dt: {dt}, steps: 1}}
gravity: [0, 0, 0]
species: [{{name: a, density: 1000}}, {{name: b, density: {rb}}}]
particles:
  - {{species: a, count: 1, radius: {r}, placement: lattice, region: {{min: [0, 0, 0], max: [0.0021, 0.0021, 0.0021]}}, velocity: [{v}, 0, 0]}}
  - {{species: b, count: 1, radius: {r}, placement: lattice, region: {{min: [0.0022, 0, 0], max: [0.0043, 0.0021, 0.0021]}}, velocity: [{mv}, 0, 0]}}
contact: {{model: linear_spring_dashpot, kn: {kn}, restitution: {e}, mu_s: 0}}
)",
                    fmt::arg("dt", dt), fmt::arg("rb", rho_b), fmt::arg("r", r), fmt::arg("v", v0),
                    fmt::arg("mv", -v0), fmt::arg("kn", kn), fmt::arg("e", e));
    testing::Harness h(y);
    auto& P = h.particles();
    REQUIRE(P.size() == 2);
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
        h.scene->advance(1);
        const bool touching = (P.x[1] - P.x[0]).norm() < 2 * r;
        touched |= touching;
        if (touched && !touching) break;
    }
    REQUIRE(touched);
    const Real vrel = (P.v[1] - P.v[0]).x();
    return vrel / (2 * v0);
}

/// A sphere falls onto a plane without gravity; returns rebound / impact speed.
Real pw_restitution(Real e, int steps_per_collision) {
    const Real r = 1e-3, kn = 1e4, v0 = 0.3;
    const Real m = mass_of(r, 2500);
    const Real dt = t_collision(kn, m, e) / steps_per_collision;
    const std::string y = fmt::format(R"(
time: {{dt: {dt}, steps: 1}}
gravity: [0, 0, 0]
species: [{{name: a, density: 2500}}]
particles:
  - {{species: a, count: 1, radius: {r}, placement: lattice, region: {{min: [0, 0.0001, 0], max: [0.0021, 0.0022, 0.0021]}}, velocity: [0, {mv}, 0]}}
contact: {{model: linear_spring_dashpot, kn: {kn}, restitution: {e}, mu_s: 0}}
geometry: [{{model: plane, point: [0, 0, 0], normal: [0, 1, 0]}}]
)",
                                      fmt::arg("dt", dt), fmt::arg("r", r), fmt::arg("mv", -v0),
                                      fmt::arg("kn", kn), fmt::arg("e", e));
    testing::Harness h(y);
    auto& P = h.particles();
    bool touched = false;
    for (int s = 0; s < 200000; ++s) {
        h.scene->advance(1);
        const bool touching = P.x[0].y() < r;
        touched |= touching;
        if (touched && !touching) break;
    }
    REQUIRE(touched);
    return P.v[0].y() / v0;
}
} // namespace

TEST_CASE("head-on particle-particle restitution equals the configured e within 1e-3") {
    for (Real e : {0.1, 0.5, 0.9, 1.0})
        for (Real rho_b : {1000.0, 8000.0}) { // equal and 1:8 masses
            const Real got = pp_restitution(e, rho_b, 2000);
            INFO("e = " << e << ", density ratio " << rho_b / 1000);
            MESSAGE(fmt::format("pp e = {} mass ratio {}: e_eff = {:.6f}", e, rho_b / 1000, got));
            CHECK(std::fabs(got - e) < 1e-3);
        }
}

TEST_CASE("sphere-plane restitution equals the configured e within 1e-3") {
    for (Real e : {0.1, 0.5, 0.9}) {
        const Real got = pw_restitution(e, 2000);
        INFO("e = " << e);
        MESSAGE(fmt::format("pw e = {}: e_eff = {:.6f}", e, got));
        CHECK(std::fabs(got - e) < 1e-3);
    }
}

TEST_CASE("e = 1: total energy drifts less than 1e-6 relative over 1e5 steps") {
    // one sphere bouncing between two planes 2 mm apart (gap), about a dozen collisions
    const Real r = 1e-3, kn = 1e4, v0 = 1.0;
    const Real m = mass_of(r, 2500);
    const Real dt =
        t_collision(kn, m, 1.0) / 400; // energy error per collision is O((dt/t_c)^2): ~1e-8 here
    const std::string y =
        fmt::format(R"(
time: {{dt: {dt}, steps: 1}}
gravity: [0, 0, 0]
species: [{{name: a, density: 2500}}]
particles:
  - {{species: a, count: 1, radius: {r}, placement: lattice, region: {{min: [0.0005, 0, 0], max: [0.0026, 0.0021, 0.0021]}}, velocity: [{v}, 0, 0]}}
contact: {{model: linear_spring_dashpot, kn: {kn}, restitution: 1.0, mu_s: 0}}
geometry:
  - {{model: plane, point: [0, 0, 0], normal: [1, 0, 0]}}
  - {{model: plane, point: [0.004, 0, 0], normal: [-1, 0, 0]}}
)",
                    fmt::arg("dt", dt), fmt::arg("r", r), fmt::arg("v", v0), fmt::arg("kn", kn));
    testing::Harness h(y);
    auto& P = h.particles();
    auto energy = [&] {
        return 0.5 * P.mass[0] * P.v[0].squaredNorm() + h.scene->contact_potential_energy();
    };
    const Real e0 = energy();
    int collisions = 0;
    bool was = false;
    Real worst = 0;
    for (int s = 0; s < 100000; ++s) {
        h.scene->advance(1);
        const bool touching = h.scene->active_contacts().second > 0;
        if (touching && !was) ++collisions;
        was = touching;
        if (!touching) worst = std::max(worst, std::fabs(energy() - e0) / e0);
    }
    INFO("collisions " << collisions << ", worst relative drift in flight " << worst);
    CHECK(collisions >= 10);
    CHECK(worst < 1e-6);
}

TEST_CASE("a settled box: kinetic energy below 1e-6 of the potential drop, bed height matches the "
          "solid volume") {
    // the example scene, smaller: 600 spheres in a 3 x 3 cm box
    testing::Harness h(R"(
time: {dt: 1.0e-5, end: 1.2}
species: [{name: glass, density: 2500}]
particles:
  - {species: glass, count: 600, radius: {uniform: [1.0e-3, 1.5e-3]}, region: {min: [0, 0.012, 0], max: [0.03, 0.08, 0.03]}}
contact: {model: linear_spring_dashpot, tc_ref: 4.0e-4, restitution: 0.5, mu_s: 0.5}
geometry: [{model: box, min: [0, 0, 0], max: [0.03, 0.09, 0.03]}]
)");
    auto& P = h.particles();
    const Vec3 g(0, -9.81, 0);
    auto pot = [&] {
        Real e = 0;
        for (std::size_t a = 0; a < P.size(); ++a) e -= P.mass[a] * g.dot(P.x[a]);
        return e;
    };
    auto kin = [&] {
        Real e = 0;
        for (std::size_t a = 0; a < P.size(); ++a)
            e += 0.5 * P.mass[a] * P.v[a].squaredNorm() +
                 0.5 * P.inertia[a] * P.omega[a].squaredNorm();
        return e;
    };
    const Real p0 = pot();
    h.scene->advance(h.scene->total_steps());
    const Real drop = p0 - pot();
    const Real ke = kin();
    INFO("potential drop " << drop << " J, kinetic " << ke << " J");
    CHECK(drop > 0);
    CHECK(ke < 1e-6 * drop);
    // bed height: the solid volume at a random-packing fraction of 0.58 +- 0.06 over the floor
    Real vs = 0, top = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        vs += 4.0 / 3.0 * kPi * std::pow(P.radius[a], 3);
        top = std::max(top, P.x[a].y() + P.radius[a]);
    }
    // mean height of particle centres is h/2 for a uniform bed: use it (robust against a few loose
    // top particles)
    Real ymean = 0;
    for (std::size_t a = 0; a < P.size(); ++a) ymean += P.x[a].y();
    ymean /= static_cast<Real>(P.size());
    const Real hbed = 2 * ymean;
    const Real phi = vs / (0.03 * 0.03 * hbed);
    INFO("bed height " << hbed << " m, top " << top << " m, solid fraction " << phi);
    MESSAGE(fmt::format("settled: KE/drop = {:.3g}, bed height {:.4f} m, solid fraction {:.3f}",
                        ke / drop, hbed, phi));
    CHECK(phi > 0.52);
    CHECK(phi < 0.64);
    CHECK(top < hbed * 1.25);
    for (std::size_t a = 0; a < P.size(); ++a)
        CHECK(P.x[a].y() > 0); // nothing fell through the floor
}
