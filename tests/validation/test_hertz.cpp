// Hertz-Mindlin-rolling in whole scenes against closed-form results (physics.md sections 3-5, 9,
// 11, 12; Chung & Ooi 2011 tests 1-4 and the gross-sliding limit).
#include <doctest/doctest.h>
#include <gmix/testing/harness.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace gmix;

namespace {
constexpr Real kPi = std::numbers::pi;

struct Ball {
    Vec3 x, v;
    Real r;
    std::string species = "a";
};

std::string vec(const Vec3& v) {
    return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", v.x(), v.y(), v.z());
}

/// A scene of explicit balls. contact: YAML of the contact list; extra: more top-level YAML.
std::string scene(Real dt, const std::vector<Ball>& balls, const std::string& contact,
                  const std::string& extra = "", const Vec3& g = Vec3::Zero(), Real rho = 2500,
                  Real v_check = 1.0) {
    std::string s = fmt::format("time: {{dt: {:.17g}, steps: 1, v_check: {}}}\ngravity: {}\n", dt,
                                v_check, vec(g));
    s += fmt::format("species: [{{name: a, density: {}}}, {{name: b, density: {}}}]\nparticles:\n",
                     rho, rho);
    for (const auto& b : balls)
        s +=
            fmt::format("  - {{species: {}, placement: explicit, radius: {:.17g}, positions: [{}], "
                        "velocities: [{}]}}\n",
                        b.species, b.r, vec(b.x), vec(b.v));
    s += "contact:\n" + contact + "\n" + extra;
    return s;
}

std::string hertz(Real e, Real kappa, bool clamp = false) {
    return fmt::format(
        "  - {{model: hertz, restitution: {}, stiffness_scale: {}, clamp_tensile_normal: {}}}", e,
        kappa, clamp ? "true" : "false");
}
const char* kPlane = "geometry: [{model: plane, point: [0, 0, 0], normal: [0, 1, 0]}]\n";

Real mass(Real r, Real rho = 2500) {
    return 4.0 / 3.0 * kPi * rho * r * r * r;
}
Real estar_default(Real kappa) {
    return kappa * 1.325e9 / (2 * (1 - 0.25 * 0.25));
}
Real t_hertz(Real ms, Real rs, Real es, Real v) {
    return 2.868 * std::pow(ms * ms / (rs * es * es * v), 0.2);
}
Real d_max(Real ms, Real rs, Real es, Real v) {
    return std::pow(15 * ms * v * v / (16 * es * std::sqrt(rs)), 0.4);
}

struct Impact {
    Real e_eff, dmax, fmax, duration, vt_out, w_out, ke_ratio;
};

/// Head-on (or oblique) impact of ball 0 on ball 1 (pp) or on the plane y = 0 (wall).
Impact run_impact(const std::string& yaml, bool wall, Real r0, Real vn0, int max_steps = 400000) {
    testing::Harness h(yaml);
    auto& P = h.particles();
    auto ke = [&] {
        Real e = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            e += 0.5 * P.mass[a] * P.v[a].squaredNorm();
            if (P.has_rotation()) e += 0.5 * P.inertia[a] * P.omega[a].squaredNorm();
        }
        return e;
    };
    const Real ke0 = ke();
    Impact r{};
    bool touched = false;
    int steps_in = 0;
    for (int s = 0; s < max_steps; ++s) {
        h.scene->advance(1);
        const Real gap =
            wall ? P.x[0].y() - r0 : (P.x[1] - P.x[0]).norm() - P.radius[0] - P.radius[1];
        const bool touching = gap < 0;
        if (touching) {
            ++steps_in;
            r.dmax = std::max(r.dmax, -gap);
            r.fmax = std::max(r.fmax, P.f[0].norm());
        }
        touched |= touching;
        if (touched && !touching) break;
    }
    REQUIRE(touched);
    r.duration = steps_in * h.scene->dt();
    if (wall) {
        r.e_eff = P.v[0].y() / vn0;
        r.vt_out = P.v[0].x();
        r.w_out = P.has_rotation() ? P.omega[0].z() : 0;
    } else {
        r.e_eff = (P.v[1] - P.v[0]).x() / vn0;
    }
    r.ke_ratio = ke() / ke0;
    return r;
}
} // namespace

TEST_CASE(
    "Chung & Ooi 1: two identical elastic spheres, peak force, peak overlap, duration vs Hertz") {
    // E = 70 GPa, nu = 0.3, rho = 2699, R = 0.1 m, 10 m/s each way (kappa = 1)
    const Real R = 0.1, v = 10, E = 7e10, nu = 0.3, rho = 2699;
    const Real es = E / (2 * (1 - nu * nu)), ms = 0.5 * mass(R, rho), rs = 0.5 * R;
    const Real th = t_hertz(ms, rs, es, 2 * v), dm = d_max(ms, rs, es, 2 * v);
    const Real fm = 4.0 / 3.0 * es * std::sqrt(rs) * std::pow(dm, 1.5);
    const std::string c = fmt::format(
        "  - {{model: hertz, restitution: 1.0, stiffness_scale: 1, E: {}, nu: {}}}", E, nu);
    const auto r = run_impact(scene(th / 2000,
                                    {{Vec3(-R - 1e-4, 0, 0), Vec3(v, 0, 0), R},
                                     {Vec3(R + 1e-4, 0, 0), Vec3(-v, 0, 0), R}},
                                    c, "", Vec3::Zero(), rho, 20),
                              false, R, 2 * v);
    MESSAGE(fmt::format("CO1: delta_max {:.6g} (Hertz {:.6g}), F_max {:.6g} (Hertz {:.6g}), t_c "
                        "{:.6g} (Hertz {:.6g})",
                        r.dmax, dm, r.fmax, fm, r.duration, th));
    CHECK(r.dmax == doctest::Approx(dm).epsilon(0.01));
    CHECK(r.fmax == doctest::Approx(fm).epsilon(0.01));
    CHECK(r.duration == doctest::Approx(th).epsilon(0.01));
    CHECK(std::fabs(r.ke_ratio - 1) < 1e-4);
    CHECK(r.e_eff == doctest::Approx(1.0).epsilon(1e-3));
}

TEST_CASE("Chung & Ooi 2: elastic sphere on a rigid plane vs Hertz") {
    const Real R = 0.1, v = 3.9, E = 7e10, nu = 0.3, rho = 2699;
    const Real es = E / (2 * (1 - nu * nu)), ms = mass(R, rho), rs = R;
    const Real th = t_hertz(ms, rs, es, v), dm = d_max(ms, rs, es, v);
    const Real fm = 4.0 / 3.0 * es * std::sqrt(rs) * std::pow(dm, 1.5);
    const std::string c = fmt::format(
        "  - {{model: hertz, restitution: 1.0, stiffness_scale: 1, E: {}, nu: {}}}", E, nu);
    const auto r = run_impact(scene(th / 2000, {{Vec3(0, R + 1e-4, 0), Vec3(0, -v, 0), R}}, c,
                                    kPlane, Vec3::Zero(), rho, 4),
                              true, R, v);
    MESSAGE(fmt::format("CO2: delta_max {:.6g} (Hertz {:.6g}), F_max {:.6g} (Hertz {:.6g}), t_c "
                        "{:.6g} (Hertz {:.6g})",
                        r.dmax, dm, r.fmax, fm, r.duration, th));
    CHECK(r.dmax == doctest::Approx(dm).epsilon(0.01));
    CHECK(r.fmax == doctest::Approx(fm).epsilon(0.01));
    CHECK(r.duration == doctest::Approx(th).epsilon(0.01));
    CHECK(std::fabs(r.ke_ratio - 1) < 1e-4);
}

TEST_CASE("Chung & Ooi 3: restitution in = out for the damped Hertz law, pp and pw, 0.01-1 m/s "
          "(kappa 1e-3) and 10 m/s (kappa 1)") {
    const Real R = 1e-3;
    for (Real kappa : {1e-3, 1.0})
        for (Real v : {0.01, 1.0, 10.0}) {
            if ((kappa < 1 && v > 1) || (kappa == 1.0 && v < 10)) continue;
            for (Real e : {0.1, 0.3, 0.5, 0.7, 0.9})
                for (bool wall : {false, true}) {
                    const Real es = estar_default(kappa), ms = wall ? mass(R) : 0.5 * mass(R),
                               rs = wall ? R : 0.5 * R;
                    const Real dt = t_hertz(ms, rs, es, v) / 100; // >= 50 steps per collision
                    const Real gap = 2 * v * dt;
                    std::vector<Ball> b =
                        wall ? std::vector<Ball>{{Vec3(0, R + gap, 0), Vec3(0, -v, 0), R}}
                             : std::vector<Ball>{{Vec3(-R - gap, 0, 0), Vec3(0.5 * v, 0, 0), R},
                                                 {Vec3(R + gap, 0, 0), Vec3(-0.5 * v, 0, 0), R}};
                    const auto r = run_impact(
                        scene(dt, b, hertz(e, kappa), wall ? kPlane : "", Vec3::Zero(), 2500, v),
                        wall, R, v);
                    INFO("e " << e << " v " << v << " kappa " << kappa << (wall ? " wall" : " pp"));
                    CHECK(std::fabs(r.e_eff - e) < 0.005);
                }
        }
    // with the tensile clamp the effective restitution rises: e = 0.5 -> 0.551
    const Real dt = t_hertz(mass(R), R, estar_default(1e-3), 0.3) / 100;
    const auto r = run_impact(
        scene(dt, {{Vec3(0, R + 1e-5, 0), Vec3(0, -0.3, 0), R}}, hertz(0.5, 1e-3, true), kPlane),
        true, R, 0.3);
    MESSAGE(fmt::format("clamp on, e = 0.5: e_eff = {:.4f}", r.e_eff));
    CHECK(std::fabs(r.e_eff - 0.551) < 0.005);
}

TEST_CASE("Chung & Ooi 4 and gross sliding: oblique impact on a plane, rebound tangential velocity "
          "and spin") {
    // tan(theta) > 7 mu (1 + e) / 2: sliding throughout, v't = vt - mu (1 + e) vn, w' = 5 mu (1 +
    // e) vn / (2 R)
    const Real R = 1e-3, v = 0.1, mu = 0.3;
    const Real dt = t_hertz(mass(R), R, estar_default(1e-3), v) / 400;
    // The analytic limit holds for the spring Coulomb test, and for the total test without the
    // tangential dashpot. With the default (total test + dashpot) the spring reset stores the
    // dashpot force, which the growing Mindlin stiffness then amplifies: see docs/validation.md.
    for (const char* variant :
         {"coulomb_test: spring", "coulomb_test: total, tangential_damping: false"}) {
        const std::string c = hertz(0.5, 1e-3, true) +
                              fmt::format("\n  - {{model: mindlin, mu_s: 0.3, {}}}", variant);
        for (Real tan_theta :
             {4.0, 6.0, 10.0}) { // well inside gross sliding (> 3.5 mu (1 + e) = 1.6)
            const Real vn = v / std::sqrt(1 + tan_theta * tan_theta), vt = vn * tan_theta;
            const auto r = run_impact(
                scene(dt, {{Vec3(0, R + 1e-6, 0), Vec3(vt, -vn, 0), R}}, c, kPlane), true, R, vn);
            const Real e = r.e_eff; // measured normal restitution (clamped law)
            const Real vt_exp = vt - mu * (1 + e) * vn;
            const Real w_exp = -5 * mu * (1 + e) * vn / (2 * R); // spin about -z for motion in +x
            INFO(std::string(variant) << ", tan theta " << tan_theta);
            MESSAGE(fmt::format("oblique ({}) tan(theta) = {}: v't = {:.6f} (analytic {:.6f}), w' "
                                "= {:.4f} (analytic {:.4f})",
                                variant, tan_theta, r.vt_out, vt_exp, r.w_out, w_exp));
            CHECK(r.vt_out == doctest::Approx(vt_exp).epsilon(0.005));
            CHECK(r.w_out == doctest::Approx(w_exp).epsilon(0.01));
        }
    }
    const std::string c = hertz(0.5, 1e-3, true) + "\n  - {model: mindlin, mu_s: 0.3}";
    {
        // the default: report the tangential impulse relative to the gross-sliding value
        const Real tan_theta = 3.0, vn = v / std::sqrt(1 + tan_theta * tan_theta),
                   vt = vn * tan_theta;
        const auto r = run_impact(
            scene(dt, {{Vec3(0, R + 1e-6, 0), Vec3(vt, -vn, 0), R}}, c, kPlane), true, R, vn);
        const Real ratio = (vt - r.vt_out) / (mu * (1 + r.e_eff) * vn);
        MESSAGE(fmt::format("oblique (default: total test + tangential dashpot) tan(theta) = 3: "
                            "tangential impulse = {:.3f} x mu x normal impulse",
                            ratio));
        CHECK(ratio <= 1.0 + 1e-9); // never more than Coulomb allows
    }
    // small angles stick at least part of the time: less tangential impulse than gross sliding
    {
        const Real tan_theta = 0.3, vn = v / std::sqrt(1 + tan_theta * tan_theta),
                   vt = vn * tan_theta;
        const auto r = run_impact(
            scene(dt, {{Vec3(0, R + 1e-6, 0), Vec3(vt, -vn, 0), R}}, c, kPlane), true, R, vn);
        CHECK(vt - r.vt_out < mu * (1 + r.e_eff) * vn);
        CHECK(r.ke_ratio < 1);
    }
}

namespace {
/// A sphere resting on the plane (static overlap), launched with v0 along x and spin w0.
struct Roll {
    std::vector<Real> t, v, w;
};
Roll roll(const std::string& contact, Real v0, Real w0, Real t_end, Real R = 1e-3,
          const Vec3& g = Vec3(0, -9.81, 0)) {
    const Real es = estar_default(1e-3), m = mass(R);
    const Real d0 = std::pow(3 * m * g.norm() / (4 * es * std::sqrt(R)), 2.0 / 3.0);
    const Real dt =
        0.1 * kPi * R * std::sqrt(2500 / (1e-3 * 4e8)) / (0.1631 * 0.25 + 0.8766); // 0.1 Rayleigh
    testing::Harness h(scene(dt, {{Vec3(0, R - d0, 0), Vec3(v0, 0, 0), R}}, contact, kPlane, g));
    auto& P = h.particles();
    P.omega[0] = Vec3(0, 0, w0);
    Roll out;
    const int n = static_cast<int>(t_end / dt);
    for (int s = 0; s < n; ++s) {
        h.scene->advance(1);
        out.t.push_back(h.scene->time());
        out.v.push_back(P.v[0].x());
        out.w.push_back(P.omega[0].z());
    }
    return out;
}
Real at(const Roll& r, Real t) {
    std::size_t k = 0;
    while (k + 1 < r.t.size() && r.t[k] < t) ++k;
    return r.v[k];
}
} // namespace

TEST_CASE("sliding to rolling: v = v0 - mu g t until t* = 2 v0 / (7 mu g), then 5/7 v0") {
    const Real v0 = 0.2, mu = 0.5, g = 9.81;
    const Real ts = 2 * v0 / (7 * mu * g);
    const auto r = roll(hertz(0.5, 1e-3) + "\n  - {model: mindlin, mu_s: 0.5}", v0, 0, 3 * ts);
    MESSAGE(fmt::format(
        "slide-roll: v(t*/2) = {:.6f} (analytic {:.6f}), v(3t*) = {:.6f} (analytic {:.6f})",
        at(r, 0.5 * ts), v0 - mu * g * 0.5 * ts, at(r, 3 * ts), 5 * v0 / 7));
    CHECK(at(r, 0.5 * ts) == doctest::Approx(v0 - mu * g * 0.5 * ts).epsilon(0.01));
    CHECK(at(r, 3 * ts) == doctest::Approx(5 * v0 / 7).epsilon(0.005));
    CHECK(std::fabs(r.w.back() * 1e-3 + r.v.back()) < 0.005 * v0); // rolling: v = -w R
}

TEST_CASE("rolling resistance: rolling starts at t* = 2 v0 / ((7 mu_s - 5 mu_r) g), then "
          "decelerates at 5/7 mu_r g") {
    const Real v0 = 0.2, mu = 0.5, mur = 0.05, g = 9.81;
    for (bool two : {false, true}) {
        const Real m_eff = two ? 2 * mur : mur;
        const Real ts = 2 * v0 / ((7 * mu - 5 * m_eff) * g);
        const auto r =
            roll(hertz(0.5, 1e-3) + fmt::format("\n  - {{model: mindlin, mu_s: {}}}\n  - {{model: "
                                                "rolling, mu_r: {}, rolling_lever: {}}}",
                                                mu, mur, two ? "2Rstar" : "Rstar"),
                 v0, 0, 4 * ts);
        const Real a = (at(r, 3.5 * ts) - at(r, 2 * ts)) / (1.5 * ts);
        MESSAGE(fmt::format("rolling resistance ({}): deceleration {:.5f} (analytic {:.5f})",
                            two ? "2Rstar" : "Rstar", -a, 5.0 / 7.0 * m_eff * g));
        CHECK(-a == doctest::Approx(5.0 / 7.0 * m_eff * g).epsilon(0.02));
        // at t* the contact point stops slipping: v(t*) = 5/7 v0 - (...) from the analytic curve
        const Real vstar = v0 - (mu * g) * ts;
        CHECK(at(r, ts) == doctest::Approx(vstar).epsilon(0.01));
    }
}

TEST_CASE("sphere on an incline: at rest for tan(theta) < mu_r, else a = 5/7 g (sin - mu_r cos)") {
    const Real mur = 0.4, g = 9.81;
    const std::string c =
        hertz(0.5, 1e-3) + "\n  - {model: mindlin, mu_s: 0.8}\n  - {model: rolling, mu_r: 0.4}";
    for (Real deg : {15.0, 30.0}) {
        const Real th = deg * kPi / 180;
        const Vec3 gv(g * std::sin(th), -g * std::cos(th), 0); // the plane is y = 0, downhill is +x
        const auto r = roll(c, 0, 0, 0.3, 1e-3, gv);
        if (std::tan(th) < mur) {
            MESSAGE(fmt::format("incline {} deg: final speed {:.3g} m/s", deg, r.v.back()));
            CHECK(std::fabs(r.v.back()) < 1e-4);
        } else {
            const Real a = (at(r, 0.3) - at(r, 0.15)) / 0.15;
            const Real ae = 5.0 / 7.0 * g * (std::sin(th) - mur * std::cos(th));
            MESSAGE(fmt::format("incline {} deg: a = {:.5f} (analytic {:.5f})", deg, a, ae));
            CHECK(a == doctest::Approx(ae).epsilon(0.02));
        }
    }
}

namespace {
std::vector<Ball> cluster(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> u(-1, 1);
    std::vector<Ball> b;
    const Real R = 1e-3;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 2; ++k)
                b.push_back({Vec3(1.98 * R * i, 1.98 * R * j, 1.98 * R * k) +
                                 0.01 * R * Vec3(u(rng), u(rng), u(rng)),
                             0.05 * Vec3(u(rng), u(rng), u(rng)), R * (1 + 0.02 * u(rng)),
                             (i + j) % 2 ? "a" : "b"});
    return b;
}
const char* kFull = "  - {model: hertz}\n  - {model: mindlin}\n  - {model: rolling}";
} // namespace

TEST_CASE("Newton's third law: an isolated cluster's total force and torque are zero") {
    testing::Harness h(scene(1e-6, cluster(5), kFull));
    auto& P = h.particles();
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<Real> u(-1, 1);
    for (auto& w : P.omega) w = 50 * Vec3(u(rng), u(rng), u(rng));
    for (int s = 0; s < 30; ++s) {
        h.scene->advance(1);
        Vec3 F = Vec3::Zero(), L = Vec3::Zero();
        Real fs = 0, ls = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            F += P.f[a];
            L += P.x[a].cross(P.f[a]) + P.torque[a];
            fs += P.f[a].norm();
            ls += P.x[a].cross(P.f[a]).norm() + P.torque[a].norm();
        }
        CHECK(h.scene->active_contacts().first > 20);
        CHECK(F.norm() <= 1e-12 * fs);
        CHECK(L.norm() <= 1e-12 * ls);
    }
}

TEST_CASE("frame objectivity: rotating the whole scene rotates all forces and torques") {
    const Eigen::Matrix3d Q =
        Eigen::AngleAxisd(1.1, Vec3(0.3, -1, 0.5).normalized()).toRotationMatrix();
    auto balls = cluster(11);
    auto rotated = balls;
    for (auto& b : rotated) {
        b.x = Q * b.x;
        b.v = Q * b.v;
    }
    testing::Harness a(scene(1e-6, balls, kFull)), b(scene(1e-6, rotated, kFull));
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<Real> u(-1, 1);
    for (std::size_t k = 0; k < balls.size(); ++k) {
        a.particles().omega[k] = 30 * Vec3(u(rng), u(rng), u(rng));
        b.particles().omega[k] = Q * a.particles().omega[k];
    }
    for (int s = 0; s < 50; ++s) {
        a.scene->advance(1);
        b.scene->advance(1);
    }
    Real worst = 0;
    const auto& A = a.particles();
    const auto& B = b.particles();
    std::vector<std::size_t> kb(B.size()); // the rotated scene may sort its particles differently
    for (std::size_t k = 0; k < B.size(); ++k) kb[static_cast<std::size_t>(B.id[k])] = k;
    for (std::size_t k = 0; k < balls.size(); ++k) {
        const std::size_t q = kb[static_cast<std::size_t>(A.id[k])];
        worst = std::max(worst, (Q * A.f[k] - B.f[q]).norm() / (A.f[k].norm() + 1e-30));
        worst =
            std::max(worst, (Q * A.torque[k] - B.torque[q]).norm() / (A.torque[k].norm() + 1e-30));
    }
    MESSAGE(fmt::format("objectivity: worst relative difference {:.3g}", worst));
    CHECK(worst < 1e-8);
}

TEST_CASE("kinetic energy never increases in a dissipative contact, grazing impacts included") {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<Real> u(0, 1);
    const Real R = 1e-3, v = 0.5;
    const Real dt = t_hertz(0.5 * mass(R), 0.5 * R, estar_default(1e-3), v) / 100;
    for (int t = 0; t < 40; ++t) {
        const Real b = 1.999 * R * std::sqrt(u(rng)); // impact parameter, grazing included
        std::vector<Ball> balls{{Vec3(-R - 2 * v * dt, 0, 0), Vec3(v, 0, 0), R},
                                {Vec3(R + 2 * v * dt, b, 0), Vec3(-v, 0, 0), R}};
        const auto r = run_impact(scene(dt, balls, kFull), false, R, 2 * v);
        INFO("impact parameter " << b / R << " R");
        CHECK(r.ke_ratio <= 1.0);
    }
}

TEST_CASE("hard case: high-speed head-on impact is seen and conserves energy at e = 1") {
    const Real R = 1e-3, v = 10;
    const Real es = estar_default(1.0), ms = 0.5 * mass(R);
    const Real dt = t_hertz(ms, 0.5 * R, es, 2 * v) / 60;
    // start far apart: many steps of approach with rebuilds, no tunnelling
    const std::string c = "  - {model: hertz, restitution: 1.0, stiffness_scale: 1}";
    const auto r = run_impact(
        scene(dt, {{Vec3(-0.01, 0, 0), Vec3(v, 0, 0), R}, {Vec3(0.01, 0, 0), Vec3(-v, 0, 0), R}}, c,
              "", Vec3::Zero(), 2500, 20),
        false, R, 2 * v);
    CHECK(std::fabs(r.e_eff - 1) < 1e-3);
    CHECK(r.dmax == doctest::Approx(d_max(ms, 0.5 * R, es, 2 * v)).epsilon(0.02));
}

TEST_CASE(
    "hard case: a particle pinched between a moving wall and a static wall stops the run cleanly") {
    const Real R = 1e-3;
    const std::string extra =
        "geometry:\n  - {model: plane, point: [0, 0, 0], normal: [0, 1, 0]}\n"
        "  - {model: plane, point: [0, 0.0021, 0], normal: [0, -1, 0], velocity: [0, -0.2, 0]}\n";
    const Real dt = 0.2 * kPi * R * std::sqrt(2500 / (1e-3 * 4e8)) / (0.1631 * 0.25 + 0.8766);
    testing::Harness h(
        scene(dt, {{Vec3(0, 0.00105, 0), Vec3::Zero(), R}}, kFull, extra, Vec3(0, -9.81, 0)));
    std::string err;
    try {
        h.scene->advance(20000);
    } catch (const RuntimeError& e) {
        err = e.what();
    }
    INFO(err);
    CHECK(err.find("exceeds checks.abort_overlap = 0.5") != std::string::npos);
    CHECK(err.find("particle id 0") != std::string::npos);
    CHECK(h.scene->max_overlap_ratio() > 0.1);
    CHECK(h.particles().x[0].allFinite());
    CHECK(h.particles().v[0].allFinite());
}

TEST_CASE("hard case: insertion never overlaps; the smallest particle sets the Rayleigh step") {
    testing::Harness h(R"(
time: {dt: {rayleigh_fraction: 0.2}, steps: 1}
species: [{name: a, density: 669}]
particles:
  - {species: a, count: 3000, radius: {uniform: [0.449e-3, 2.0e-3]}, region: {min: [0, 0, 0], max: [0.05, 0.05, 0.05]}}
contact: [{model: hertz}]
)");
    const auto& P = h.particles();
    Real rmin = 1;
    for (std::size_t a = 0; a < P.size(); ++a) {
        rmin = std::min(rmin, P.radius[a]);
        CHECK(P.radius[a] >= 0.449e-3);
        CHECK(P.radius[a] <= 2.0e-3);
    }
    Real worst = 1;
    for (std::size_t a = 0; a < P.size(); ++a)
        for (std::size_t b = a + 1; b < P.size(); ++b)
            worst = std::min(worst, (P.x[a] - P.x[b]).norm() - P.radius[a] - P.radius[b]);
    CHECK(worst >= 0);
    // the step comes from the lower bound of the distribution (deterministic), not the smallest
    // sample
    CHECK(rmin > 0.449e-3);
    const Real tr = kPi * 0.449e-3 * std::sqrt(669 / (1e-3 * 4e8)) / (0.1631 * 0.25 + 0.8766);
    CHECK(h.scene->dt() == doctest::Approx(0.2 * tr).epsilon(1e-12));
    // physics.md section 9: R_min = 0.449 mm gives a Rayleigh step of 6.29e-5 s
    CHECK(kPi * 0.449e-3 * std::sqrt(669 / (1e-3 * 4e8)) / (0.1631 * 0.25 + 0.8766) ==
          doctest::Approx(6.29e-5).epsilon(2e-3));
}

TEST_CASE("hard case: a sphere rolling for many revolutions keeps its speed and gains no energy") {
    const Real R = 1e-3, v0 = 0.1;
    const auto r = roll(hertz(0.5, 1e-3) +
                            "\n  - {model: mindlin, mu_s: 0.8}\n  - {model: rolling, mu_r: 0.0}",
                        v0, -v0 / R, 0.4, R);
    const Real revs = v0 * 0.4 / (2 * kPi * R);
    Real vmax = 0;
    for (Real x : r.v) vmax = std::max(vmax, x);
    MESSAGE(fmt::format("rolling {:.1f} revolutions: v_end/v0 = {:.8f}, max v/v0 = {:.8f}", revs,
                        r.v.back() / v0, vmax / v0));
    CHECK(revs > 5);
    CHECK(r.v.back() == doctest::Approx(v0).epsilon(1e-3));
    CHECK(vmax <= v0 * (1 + 1e-3));
}

TEST_CASE("hard case: a contact that ends and re-forms starts from zero history") {
    // a spinning sphere bouncing on a plane: between contacts every history row is zero
    const Real R = 1e-3;
    const Real dt = t_hertz(mass(R), R, estar_default(1e-3), 0.3) / 100;
    testing::Harness h(scene(dt, {{Vec3(0, R + 1e-4, 0), Vec3(0.1, -0.3, 0), R}}, kFull, kPlane,
                             Vec3(0, -9.81, 0)));
    h.particles().omega[0] = Vec3(0, 0, 100);
    int contacts = 0, checked = 0;
    bool was = false;
    for (int s = 0; s < 60000; ++s) {
        h.scene->advance(1);
        const auto& C = h.scene->pw_contacts();
        const bool touching = h.scene->active_contacts().second > 0;
        if (touching && !was) {
            ++contacts;
            // the first step of a new contact: |xi| = |v_t| dt at most (fresh spring)
            for (std::size_t c = 0; c < C.size(); ++c)
                if (C.touching[c]) {
                    const Vec3 xi(C.history(0)[3 * c], C.history(0)[3 * c + 1],
                                  C.history(0)[3 * c + 2]);
                    CHECK(xi.norm() <= 0.2 * dt * 1.01 + 100 * R * dt);
                }
        }
        for (std::size_t c = 0; c < C.size(); ++c)
            if (!C.touching[c]) {
                for (int w = 0; w < 3; ++w) {
                    CHECK(C.history(0)[3 * c + static_cast<std::size_t>(w)] == 0.0);
                    CHECK(C.history(1)[3 * c + static_cast<std::size_t>(w)] == 0.0);
                }
                ++checked;
            }
        was = touching;
    }
    CHECK(contacts >= 2);
    CHECK(checked > 100);
}
