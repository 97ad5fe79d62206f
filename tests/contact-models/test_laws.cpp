// The Hertz-Mindlin-rolling laws as pure functions: invariants that
// must hold for any input, checked without a scene.
#include <doctest/doctest.h>

#include "hertz_family.hpp"

#include <cmath>
#include <random>

using namespace gmix;
using namespace gmix::hm;

namespace {
Vec3 rotate_z(const Vec3& v, Real a) {
    return Vec3(std::cos(a) * v.x() - std::sin(a) * v.y(),
                std::sin(a) * v.x() + std::cos(a) * v.y(), v.z());
}
} // namespace

TEST_CASE("long sliding: |Ft| = mu |Fn| to 1e-12, spring bounded and tangent, over 1e6 steps") {
    MindlinConfig c; // defaults: total test, damping on, project_rescale
    const Real mu = 0.8, G = 1e5, beta = restitution_beta(0.5), dt = 1e-5, fn = 0.05, m = 1e-4;
    const Real s = std::sqrt(1e-3 * 1e-5);
    Vec3 xi = Vec3::Zero();
    const Vec3 n(0, 1, 0);
    const Vec3 vt(0.3, 0, 0.1);
    Real worst = 0, xmax = 0;
    const Real st = 8 * G * s;
    const Real gt = -kDampPrefactor * beta * std::sqrt(st * m);
    const Real bound = (mu * fn + gt * vt.norm()) / st * (1 + 1e-12);
    for (int k = 0; k < 1000000; ++k) {
        const Vec3 f = mindlin_force(c, mu, G, beta, xi, n, vt, s, m, fn, dt);
        CHECK(f.norm() <= mu * fn * (1 + 1e-12));
        if (k > 2000) worst = std::max(worst, std::fabs(f.norm() / (mu * fn) - 1));
        xmax = std::max(xmax, xi.norm());
        CHECK_MESSAGE(std::fabs(xi.dot(n)) <= 1e-12 * xi.norm() + 1e-300,
                      "xi leaves the tangent plane");
        if (k % 100000 == 0) CHECK(xi.norm() <= bound);
    }
    CHECK(worst < 1e-12);
    CHECK(xmax <= bound);
}

TEST_CASE("spring Coulomb test: the cap holds and the dashpot is dropped while sliding") {
    MindlinConfig c;
    c.total_test = false;
    Vec3 xi = Vec3::Zero();
    const Vec3 n(0, 0, 1);
    for (int k = 0; k < 10000; ++k) {
        const Vec3 f = mindlin_force(c, 0.5, 1e5, restitution_beta(0.5), xi, n, Vec3(0.2, 0.1, 0),
                                     1e-4, 1e-4, 0.02, 1e-5);
        CHECK(f.norm() <= 0.5 * 0.02 * (1 + 1e-12));
    }
}

TEST_CASE(
    "rigid rotation of a touching pair by more than 90 degrees keeps |xi| and xi in the plane") {
    MindlinConfig c;
    RollingConfig r;
    const Real s = 1e-4, m = 1e-4, fn = 0.1, dt = 1e-5;
    Vec3 xi(0, 2e-6, 0), xr = Vec3::Zero();
    Vec3 n(1, 0, 0);
    // an initial sticking spring perpendicular to n
    const Real l0 = xi.norm();
    const Real da = 1e-3; // rad per step; 2000 steps = 114 degrees
    for (int k = 0; k < 2000; ++k) {
        n = rotate_z(n, da);
        // rigid rotation: relative velocity at the contact point is zero, omega_i = omega_j
        const Vec3 f =
            mindlin_force(c, 0.8, 1e5, restitution_beta(0.5), xi, n, Vec3::Zero(), s, m, fn, dt);
        const Vec3 tq = rolling_torque(r, 0.4, 1e5, restitution_beta(0.5), xr, n, Vec3::Zero(),
                                       1e-3, s, m, fn, dt);
        CHECK(std::fabs(xi.norm() / l0 - 1) < 1e-10);
        CHECK(std::fabs(xi.dot(n)) < 1e-12 * xi.norm());
        CHECK(tq.norm() == 0.0);
        CHECK(f.norm() > 0);
    }
    // 'project' loses length when the frame turns without the spring turning with it
    MindlinConfig p;
    p.rescale = false;
    Vec3 a(0, 1e-6, 0), na(1, 0, 0);
    for (int k = 0; k < 1000; ++k) {
        na = rotate_z(na, da);
        mindlin_force(p, 0.8, 1e5, restitution_beta(0.5), a, na, Vec3::Zero(), s, m, fn, dt);
    }
    CHECK(a.norm() < 1e-6 * (1 - 1e-4)); // shrinks by cos(da) per step
    CHECK(a.norm() > 0.99e-6);
}

TEST_CASE("frame indifference of the laws: rotating every input rotates every output") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<Real> u(-1, 1);
    MindlinConfig c;
    RollingConfig r;
    const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    for (int t = 0; t < 100; ++t) {
        Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
        Vec3 vt = Vec3(u(rng), u(rng), u(rng));
        vt -= vt.dot(n) * n;
        const Vec3 w(u(rng), u(rng), u(rng));
        Vec3 xi = 1e-6 * Vec3(u(rng), u(rng), u(rng)), xr = 1e-6 * Vec3(u(rng), u(rng), u(rng));
        Vec3 xi2 = Q * xi, xr2 = Q * xr;
        const Vec3 f1 = mindlin_force(c, 0.8, 1e5, -0.2, xi, n, vt, 1e-4, 1e-4, 0.1, 1e-5);
        const Vec3 f2 = mindlin_force(c, 0.8, 1e5, -0.2, xi2, Q * n, Q * vt, 1e-4, 1e-4, 0.1, 1e-5);
        const Vec3 t1 = rolling_torque(r, 0.4, 1e5, -0.2, xr, n, w, 1e-3, 1e-4, 1e-4, 0.1, 1e-5);
        const Vec3 t2 =
            rolling_torque(r, 0.4, 1e5, -0.2, xr2, Q * n, Q * w, 1e-3, 1e-4, 1e-4, 0.1, 1e-5);
        CHECK((Q * f1 - f2).norm() <= 1e-12 * (f1.norm() + 1e-300));
        CHECK((Q * t1 - t2).norm() <= 1e-12 * (t1.norm() + 1e-300));
        CHECK((Q * xi - xi2).norm() <= 1e-12 * xi.norm());
    }
}

TEST_CASE("Hertz normal law: elastic force, restitution damping, clamp") {
    Real s;
    const Real E = 7e8, R = 1e-3, d = 1e-5, m = 1e-3;
    CHECK(hertz_normal(E, 0.0, false, d, R, m, -1.0, s) ==
          doctest::Approx(4.0 / 3.0 * E * std::sqrt(R) * std::pow(d, 1.5)).epsilon(1e-14));
    CHECK(s == doctest::Approx(std::sqrt(R * d)));
    const Real beta = restitution_beta(0.5);
    const Real damped = hertz_normal(E, beta, false, d, R, m, 1.0, s); // separating: damping pulls
    const Real gn = 2 * std::sqrt(5.0 / 6.0) * (-beta) * std::sqrt(2 * E * std::sqrt(R * d) * m);
    CHECK(damped ==
          doctest::Approx(4.0 / 3.0 * E * std::sqrt(R) * std::pow(d, 1.5) - gn).epsilon(1e-13));
    CHECK(hertz_normal(E, beta, true, 1e-9, R, m, 10.0, s) == 0.0); // tensile clamped
    CHECK(hertz_normal(E, beta, false, 1e-9, R, m, 10.0, s) < 0.0);
    CHECK(hertz_energy(E, d, R) ==
          doctest::Approx(8.0 / 15.0 * E * std::sqrt(R) * std::pow(d, 2.5)));
}

TEST_CASE("effective moduli for every moduli_mode match their closed forms (kappa = 1)") {
    const Material m{1.325e9, 4e8, 0.25};
    auto e = effective("material_with_nu", m, m, 1.0);
    CHECK(e.Estar == doctest::Approx(7.067e8).epsilon(1e-3));
    CHECK(e.Gstar == doctest::Approx(1.143e8).epsilon(1e-3));
    CHECK(4 * e.Gstar / e.Estar == doctest::Approx(0.647).epsilon(1e-3));
    e = effective("material_E_nu", m, m, 1.0);
    CHECK(e.Gstar == doctest::Approx(1.514e8).epsilon(1e-3));
    CHECK(4 * e.Gstar / e.Estar == doctest::Approx(0.857).epsilon(1e-3));
    e = effective("effective_given", m, m, 1.0);
    CHECK(e.Estar == 1.325e9);
    CHECK(4 * e.Gstar / e.Estar == doctest::Approx(1.208).epsilon(1e-3));
    e = effective("implied_nu", m, m, 1.0);
    CHECK(e.Estar == doctest::Approx(1.164e9).epsilon(1e-3));
    CHECK(e.Gstar == doctest::Approx(1.488e8).epsilon(1e-3));
    e = effective("peer_demo_compat", m, m, 1.0);
    CHECK(4 * e.Gstar / e.Estar == doctest::Approx(3.31).epsilon(1e-2));
    e = effective("material_with_nu", m, m, 1e-3);
    CHECK(e.Estar == doctest::Approx(7.067e5).epsilon(1e-3));
    // Rayleigh inputs: nu = 0.656 for implied_nu
    CHECK(rayleigh_nu_g("implied_nu", m).first == doctest::Approx(0.65625));
}

TEST_CASE("rolling: cap mu_r |Fn| lever, direction opposes the rolling velocity, 2Rstar doubles "
          "the lever") {
    RollingConfig r;
    r.fr = 0;
    Vec3 xr = Vec3::Zero();
    const Vec3 n(0, 1, 0), w(0, 0, -50); // rolling in +x on a plane below
    Vec3 tq;
    for (int k = 0; k < 100000; ++k)
        tq = rolling_torque(r, 0.4, 1e5, -0.2, xr, n, w, 1e-3, 1e-4, 1e-4, 0.1, 1e-5);
    CHECK(tq.norm() == doctest::Approx(0.4 * 0.1 * 1e-3).epsilon(1e-12));
    CHECK(tq.dot(w) < 0); // resists the spin
    RollingConfig r2 = r;
    r2.two_rstar = true;
    Vec3 xr2 = Vec3::Zero();
    for (int k = 0; k < 100000; ++k)
        tq = rolling_torque(r2, 0.4, 1e5, -0.2, xr2, n, w, 1e-3, 1e-4, 1e-4, 0.1, 1e-5);
    CHECK(tq.norm() == doctest::Approx(0.4 * 0.1 * 2e-3).epsilon(1e-12));
}
