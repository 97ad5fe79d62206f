// Hertz-Mindlin-rolling in whole scenes against closed-form results (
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

namespace {
/// An oblique impact on the plane y = 0 with the friction impulses the code delivers: the
/// tangential and compressive-normal impulses per unit mass, and the overlap weighted by the
/// tangential force (the contact point, hence the lever R - delta/2, the code uses).
struct Oblique {
    Real vt_out = 0, w_out = 0, e_eff = 0, jn_plus = 0, jt = 0, delta_ft = 0, ke_ratio = 0;
};
Oblique oblique(const std::string& yaml, Real R, Real vn, Real w0 = 0) {
    testing::Harness h(yaml);
    auto& P = h.particles();
    P.omega[0] = Vec3(0, 0, w0);
    const Real m = P.mass[0], dt = h.scene->dt();
    const Real ke0 = 0.5 * m * P.v[0].squaredNorm() + 0.5 * P.inertia[0] * P.omega[0].squaredNorm();
    Oblique o;
    bool touched = false;
    Real wsum = 0;
    for (int s = 0; s < 2000000; ++s) {
        h.scene->advance(1);
        const Real gap = P.x[0].y() - R;
        if (gap < 0) {
            touched = true;
            o.jn_plus += std::max<Real>(P.f[0].y(), 0) * dt / m;
            o.jt += -P.f[0].x() * dt / m;
            o.delta_ft += std::fabs(P.f[0].x()) * (-gap);
            wsum += std::fabs(P.f[0].x());
        } else if (touched) {
            break;
        }
    }
    REQUIRE(touched);
    o.delta_ft = wsum > 0 ? o.delta_ft / wsum : 0;
    o.vt_out = P.v[0].x();
    o.w_out = P.omega[0].z();
    o.e_eff = P.v[0].y() / vn;
    o.ke_ratio =
        (0.5 * m * P.v[0].squaredNorm() + 0.5 * P.inertia[0] * P.omega[0].squaredNorm()) / ke0;
    return o;
}
} // namespace

TEST_CASE("gross sliding with the default friction: the whole Coulomb impulse, at several angles "
          "and mu") {
    // A sphere (R = 1.35 mm, rho = 640) hits a plane; unclamped Hertz (E = 1.325e6 Pa, kappa = 1,
    // e = 0.5) and mindlin with every key at its default except mu_s. Sliding throughout
    // (tan theta > 7 mu (1 + e) / 2), so Coulomb's law gives dv_t = mu J_n / m and dw = 5 mu J_n
    // / (2 m R) for a lever R. J_n is the compressive normal impulse: the cap is mu max(F_n, 0),
    // and the unclamped damped Hertz law ends with a short tensile tail (F_n < 0), so J_n exceeds
    // the net (1 + e) m v_n of rigid-body theory by a few per cent (measured and printed). The
    // code's lever is R - delta/2 (the contact point in the middle of the overlap), so the spin
    // is compared with the value for that lever at the tangential-force-weighted overlap.
    const Real R = 1.35e-3, rho = 640, E = 1.325e6;
    const Real es = E / (2 * (1 - 0.25 * 0.25));
    const std::string hz =
        fmt::format("  - {{model: hertz, E: {}, stiffness_scale: 1, restitution: 0.5}}", E);
    struct Case {
        Real mu, vn, vt;
    };
    std::vector<Case> cases{{0.3, 0.5, 2.0}}; // the case of the bug report: tan theta = 4
    for (Real mu : {0.1, 0.3, 0.8})
        for (Real k : {1.5, 3.0, 8.0}) {
            const Real tan_theta = k * 3.5 * mu * 1.5, v = 1.0;
            cases.push_back({mu, v / std::sqrt(1 + tan_theta * tan_theta),
                             v * tan_theta / std::sqrt(1 + tan_theta * tan_theta)});
        }
    for (const auto& c : cases) {
        const Real vmax = std::hypot(c.vn, c.vt);
        const Real dt = t_hertz(mass(R, rho), R, es, c.vn) / 400;
        const std::string contact = hz + fmt::format("\n  - {{model: mindlin, mu_s: {}}}", c.mu);
        const auto o = oblique(scene(dt, {{Vec3(0, R + 1e-7, 0), Vec3(c.vt, -c.vn, 0), R}}, contact,
                                     kPlane, Vec3::Zero(), rho, std::max(c.vn, vmax / 15)),
                               R, c.vn);
        const Real dvt_rigid = c.mu * (1 + o.e_eff) * c.vn; // net normal impulse
        const Real dvt_coulomb = c.mu * o.jn_plus;          // compressive normal impulse
        const Real dvt = c.vt - o.vt_out;
        const Real w_lever = -5 * dvt_coulomb * (R - 0.5 * o.delta_ft) / (2 * R * R);
        INFO("mu " << c.mu << ", vn " << c.vn << ", vt " << c.vt);
        MESSAGE(fmt::format("gross sliding mu = {}, tan theta = {:.3f}: dv_t / (mu J_n+ / m) = "
                            "{:.5f}, dv_t / (mu (1 + e) v_n) = {:.5f} (tensile tail {:.2f} % of "
                            "the net normal impulse), e = {:.4f}, w' / (lever R - delta/2 at "
                            "delta = {:.3g} R) = {:.5f}",
                            c.mu, c.vt / c.vn, dvt / dvt_coulomb, dvt / dvt_rigid,
                            100 * (o.jn_plus / ((1 + o.e_eff) * c.vn) - 1), o.e_eff, o.delta_ft / R,
                            o.w_out / w_lever));
        CHECK(o.e_eff == doctest::Approx(0.5).epsilon(0.005));
        CHECK(dvt == doctest::Approx(dvt_coulomb).epsilon(0.005));
        CHECK(o.w_out == doctest::Approx(w_lever).epsilon(0.005));
        CHECK(o.jn_plus >= (1 + o.e_eff) * c.vn); // the tail only adds compressive impulse
        CHECK(o.jn_plus <= 1.05 * (1 + o.e_eff) * c.vn);
    }
}

TEST_CASE("the previous scheme (coulomb_test: total) delivers less than the Coulomb impulse") {
    // Kept selectable for comparison: the reset stores the dashpot force in the spring. Clamped
    // normal law (no tensile tail), R = 1 mm, kappa = 1e-3, 0.1 m/s at tan theta = 3.
    const Real R = 1e-3, v = 0.1, mu = 0.3, tan_theta = 3.0;
    const Real vn = v / std::sqrt(1 + tan_theta * tan_theta), vt = vn * tan_theta;
    const Real dt = t_hertz(mass(R), R, estar_default(1e-3), v) / 400;
    for (const char* test : {"spring", "total"}) {
        const std::string contact =
            hertz(0.5, 1e-3, true) +
            fmt::format("\n  - {{model: mindlin, mu_s: {}, coulomb_test: {}}}", mu, test);
        const auto o = oblique(
            scene(dt, {{Vec3(0, R + 1e-6, 0), Vec3(vt, -vn, 0), R}}, contact, kPlane), R, vn);
        const Real ratio = (vt - o.vt_out) / (mu * o.jn_plus);
        MESSAGE(fmt::format("coulomb_test {}, tan theta = 3: tangential impulse = {:.4f} x mu J_n",
                            test, ratio));
        CHECK(ratio <= 1.0 + 1e-9); // never more than Coulomb allows
        if (std::string(test) == "total")
            CHECK(ratio < 0.9);
        else
            CHECK(ratio > 0.995);
    }
}

TEST_CASE(
    "Chung & Ooi 4 variants: clamped normal law, spring test and total test without dashpot") {
    const Real R = 1e-3, v = 0.1, mu = 0.3;
    const Real dt = t_hertz(mass(R), R, estar_default(1e-3), v) / 400;
    for (const char* variant :
         {"coulomb_test: spring", "coulomb_test: total, tangential_damping: false"}) {
        const std::string c = hertz(0.5, 1e-3, true) +
                              fmt::format("\n  - {{model: mindlin, mu_s: 0.3, {}}}", variant);
        for (Real tan_theta : {4.0, 6.0, 10.0}) {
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
    // small angles stick at least part of the time: less tangential impulse than gross sliding
    const std::string c = hertz(0.5, 1e-3, true) + "\n  - {model: mindlin, mu_s: 0.3}";
    const Real tan_theta = 0.3, vn = v / std::sqrt(1 + tan_theta * tan_theta), vt = vn * tan_theta;
    const auto r = run_impact(scene(dt, {{Vec3(0, R + 1e-6, 0), Vec3(vt, -vn, 0), R}}, c, kPlane),
                              true, R, vn);
    CHECK(vt - r.vt_out < mu * (1 + r.e_eff) * vn);
    CHECK(r.ke_ratio < 1);
}

TEST_CASE("a rolling impact reaches the rolling cap mu_r R* integral(F_n) dt") {
    // A spinning sphere (spin axis in the plane) drops onto the plane with no sliding friction
    // (no mindlin), so only the rolling torque changes its spin: with the default spring test
    // the torque sits at the cap mu_r R* max(F_n, 0) throughout, R* = R on a wall.
    const Real R = 1.35e-3, rho = 640, E = 1.325e6, es = E / (2 * (1 - 0.25 * 0.25));
    const Real vn = 0.5, w0 = 1000;
    const Real dt = t_hertz(mass(R, rho), R, es, vn) / 400;
    for (Real mur : {0.05, 0.1, 0.4}) {
        const std::string contact = fmt::format(
            "  - {{model: hertz, E: {}, stiffness_scale: 1, restitution: 0.5}}\n  - {{model: "
            "rolling, mu_r: {}}}",
            E, mur);
        testing::Harness h(scene(dt, {{Vec3(0, R + 1e-7, 0), Vec3(0, -vn, 0), R}}, contact, kPlane,
                                 Vec3::Zero(), rho, 2.0));
        auto& P = h.particles();
        P.omega[0] = Vec3(0, 0, w0);
        Real jn = 0;
        bool touched = false;
        for (int s = 0; s < 2000000; ++s) {
            h.scene->advance(1);
            if (P.x[0].y() < R) {
                touched = true;
                jn += std::max<Real>(P.f[0].y(), 0) * h.scene->dt();
            } else if (touched) {
                break;
            }
        }
        REQUIRE(touched);
        const Real dw_cap = mur * R * jn / P.inertia[0];
        const Real dw = w0 - P.omega[0].z();
        MESSAGE(
            fmt::format("rolling impact mu_r = {}: dw = {:.5g} rad/s, cap {:.5g} (ratio {:.5f})",
                        mur, dw, dw_cap, dw / dw_cap));
        CHECK(dw == doctest::Approx(dw_cap).epsilon(0.01));
        CHECK(P.v[0].x() == doctest::Approx(0.0)); // no sliding friction: no tangential force
    }
}

TEST_CASE("time-step advisor: the coupled tangential/rolling/rotation mode is checked, and its "
          "frequency matches the closed form") {
    // material_E_nu: G = E / (2 (1 + nu)), so 8 G* / k_n = 4 G* / E* = 2 (1 - nu) / (2 - nu);
    // a stiff tangential spring (c_t = 2.5) makes the coupled mode the binding one. A sphere on a
    // wall couples translation, spin and the rolling spring: omega^2 = lambda_max(M^-1 K) with
    // M = diag(m, 2m/5) in (x, R theta), K = [[k_t, k_t], [k_t, k_t + k_r]], k_r = 8 G* sqrt(R
    // delta), k_t = c_t k_r, at the peak overlap of the reference collision on the wall.
    const Real R = 1e-3, v = 1.0, kappa = 1e-3, nu = 0.25, E = 1.325e9;
    const Real es = kappa * E / (2 * (1 - nu * nu));
    const Real g = E / (2 * (1 + nu)), gs = kappa * g / (2 * (2 - nu));
    const Real m = mass(R);
    const Real th_wall = t_hertz(m, R, es, v), dm = d_max(m, R, es, v);
    const Real ct = 2.5;
    const Real kn = 2 * es * std::sqrt(R * dm), kr = 8 * gs * std::sqrt(R * dm), kt = ct * kr;
    const Real a = kt / m, b = kt / m, c = 2.5 * kt / m, d = 2.5 * (kt + kr) / m;
    const Real w_wall =
        std::sqrt(0.5 * (a + d + std::sqrt((a + d) * (a + d) - 4 * (a * d - b * c))));
    // two equal spheres (m* = m/2, R* = R/2): the slip mode, relative sliding with both spins,
    // has omega^2 = k_t (1/m* + 2 R^2 / I) = 7 k_t / m
    const Real dm_p = d_max(0.5 * m, 0.5 * R, es, v);
    const Real kt_p = ct * 8 * gs * std::sqrt(0.5 * R * dm_p);
    const Real kn_p = 2 * es * std::sqrt(0.5 * R * dm_p);
    const Real w_pair = std::sqrt(7 * kt_p / m);
    const Real w_exp = std::max(w_wall, w_pair);
    MESSAGE(fmt::format("coupled mode: on a wall omega = {:.5g} rad/s = {:.3f} x the normal omega "
                        "at peak overlap; pair slip mode {:.5g} rad/s = {:.3f} x",
                        w_wall, w_wall / std::sqrt(kn / m), w_pair,
                        w_pair / std::sqrt(kn_p / (0.5 * m))));
    const std::string contact = fmt::format(
        "  - {{model: hertz, moduli_mode: material_E_nu, stiffness_scale: {}}}\n  - {{model: "
        "mindlin, tangential_stiffness_factor: {}}}\n  - {{model: rolling}}",
        kappa, ct);
    const std::string fused = fmt::format(
        "  - {{model: hertz_mindlin_rolling, moduli_mode: material_E_nu, stiffness_scale: {}, "
        "tangential_stiffness_factor: {}}}",
        kappa, ct);
    // the pair collision is the shorter one; 8.5 steps on it pass the normal check (>= 8)
    const Real th_pair = t_hertz(0.5 * m, 0.5 * R, es, v);
    const Real dt_ok_normal = th_pair / 8.5;
    for (const auto& c_yaml : {contact, fused}) {
        auto yaml = [&](Real dt, const std::string& extra) {
            return scene(dt, {{Vec3(0, 0.01, 0), Vec3::Zero(), R}}, c_yaml,
                         std::string(kPlane) + extra);
        };
        // omega dt above the limit: an error naming the mode, although the normal mode passes
        const Real wdt = w_exp * dt_ok_normal;
        INFO("omega dt at 8.5 steps per collision: " << wdt);
        CHECK(wdt > 1.0);
        bool threw = false;
        try {
            testing::Harness h(yaml(dt_ok_normal, ""));
        } catch (const ConfigError& e) {
            threw = std::string(e.what()).find("coupled tangential/rolling/rotation") !=
                    std::string::npos;
        }
        CHECK(threw);
        // the advisor's omega equals the closed form: the limit moves the boundary exactly
        testing::Harness ok(yaml(0.99 / w_exp, ""));
        CHECK(ok.scene->dt() == doctest::Approx(0.99 / w_exp));
        bool threw2 = false;
        try {
            testing::Harness h(yaml(1.01 / w_exp, ""));
        } catch (const ConfigError&) {
            threw2 = true;
        }
        CHECK(threw2);
    }
    (void)th_wall;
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
    // R_min = 0.449 mm gives a Rayleigh step of 6.29e-5 s (0.2 x Rayleigh)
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

TEST_CASE("the deep-contact measure: prescribed overlaps give the exact fractions per phase") {
    // a sphere pressed onto a plate and a pair pressed together, held at prescribed overlaps (no
    // gravity, v = f = 0 before every step, so the integrator leaves the centres where they are)
    // for known numbers of steps; phase 'a' is the first 50 steps, 'b' the next 50.
    //   wall: 40 steps at 0.2 R*, 30 at 0.4, 20 at 0.6, 10 apart; pair: 50 at 0.1 R*, 50 at 0.55
    const Real R = 1e-3, dt = 1e-6;
    const std::string extra =
        std::string(kPlane) + fmt::format("checks: {{phases: [{{name: a, until: {:.17g}}}, {{name: "
                                          "b}}], abort_overlap: 3}}\n",
                                          50.5 * dt);
    testing::Harness h(scene(dt,
                             {{Vec3(0, R, 0), Vec3::Zero(), R},
                              {Vec3(0.01, 0.01, 0), Vec3::Zero(), R},
                              {Vec3(0.01 + 2 * R, 0.01, 0), Vec3::Zero(), R}},
                             kFull, extra));
    auto& P = h.particles();
    for (int s = 1; s <= 100; ++s) {
        const Real dw = s <= 40 ? 0.2 : s <= 70 ? 0.4 : s <= 90 ? 0.6 : -0.5; // wall, in R* = R
        const Real dp = s <= 50 ? 0.1 : 0.55;                                 // pair, R* = R/2
        P.x[0] = Vec3(0, R * (1 - dw), 0);
        P.x[2] = P.x[1] + Vec3(2 * R - dp * 0.5 * R, 0, 0);
        for (std::size_t a = 0; a < P.size(); ++a) {
            P.v[a].setZero();
            P.f[a].setZero();
            P.omega[a].setZero();
        }
        h.scene->advance(1);
    }
    const auto& ph = h.scene->overlap_phases();
    REQUIRE(ph.size() == 2);
    const PhaseOverlap &a = ph[0], &b = ph[1];
    CHECK(a.steps == 50);
    CHECK(b.steps == 50);
    CHECK(a.contact_steps[0] == 50);
    CHECK(a.contact_steps[1] == 50);
    CHECK(b.contact_steps[0] == 50);
    CHECK(b.contact_steps[1] == 40);
    // above 0.3 R*: a: the 10 wall steps at 0.4; b: all 90; above 0.5 R*: a none; b 20 + 50
    CHECK(a.fraction_above(false) == doctest::Approx(10.0 / 100).epsilon(1e-12));
    CHECK(a.fraction_above(true) == 0.0);
    CHECK(b.fraction_above(false) == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(b.fraction_above(true) == doctest::Approx(70.0 / 90).epsilon(1e-12));
    CHECK(b.fraction_above(true, 0) == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(b.fraction_above(true, 1) == doctest::Approx(20.0 / 40).epsilon(1e-12));
    // contact-time-weighted mean depth, to 1e-5: the integrator still moves each centre by
    // about 1e-7 of the overlap during a step (the force of the step before)
    CHECK(a.mean_depth() == doctest::Approx((40 * 0.2 + 10 * 0.4 + 50 * 0.1) / 100).epsilon(1e-5));
    CHECK(b.mean_depth() == doctest::Approx((20 * 0.4 + 20 * 0.6 + 50 * 0.55) / 90).epsilon(1e-5));
    CHECK(a.mean_depth(1) == doctest::Approx((40 * 0.2 + 10 * 0.4) / 50).epsilon(1e-5));
    CHECK(b.mean_depth(0) == doctest::Approx(0.55).epsilon(1e-5));
    CHECK(b.max_pw == doctest::Approx(0.6).epsilon(1e-9));
}
