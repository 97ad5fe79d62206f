// gmix bench accuracy: sweep dt over {0.05 .. 0.4} x Rayleigh and stiffness_scale over
// {1e-4 .. 1} for the sphere-plane and two-sphere impacts (Hertz with restitution damping), and
// report the restitution error, the peak-overlap error, the energy error at e = 1, steps per
// collision and the cost (steps per simulated second, and measured wall time).
#include "bench.hpp"

#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

namespace gmix::bench {
namespace {

constexpr Real kR = 1e-3, kRho = 669, kV = 1.0; // paper density, 1 mm, v_check

struct Outcome {
    Real e_eff = 0, dmax = 0, steps_in = 0, wall = 0, dt = 0;
};

std::string scene_yaml(bool wall, Real kappa, Real frac_or_dt, bool explicit_dt, Real e, Real gap) {
    std::string parts;
    if (wall)
        parts = fmt::format("  - {{species: a, placement: explicit, radius: {r}, positions: [[0, "
                            "{y}, 0]], velocities: [[0, {mv}, 0]]}}\n",
                            fmt::arg("r", kR), fmt::arg("y", kR + gap), fmt::arg("mv", -kV));
    else
        parts = fmt::format("  - {{species: a, placement: explicit, radius: {r}, positions: "
                            "[[{mx}, 0, 0], [{px}, 0, 0]], "
                            "velocities: [[{hv}, 0, 0], [{mhv}, 0, 0]]}}\n",
                            fmt::arg("r", kR), fmt::arg("mx", -kR - gap), fmt::arg("px", kR + gap),
                            fmt::arg("hv", 0.5 * kV), fmt::arg("mhv", -0.5 * kV));
    const std::string dt = explicit_dt ? fmt::format("{:.17g}", frac_or_dt)
                                       : fmt::format("{{rayleigh_fraction: {}}}", frac_or_dt);
    return fmt::format(
        "time: {{dt: {dt}, steps: 1, dt_check: warn, v_check: {v}}}\ngravity: [0, 0, 0]\n"
        "species: [{{name: a, density: {rho}}}]\nparticles:\n{parts}"
        "contact: [{{model: hertz, stiffness_scale: {k}, restitution: {e}}}]\n{geo}"
        "checks: {{abort_overlap: 10, warn_overlap: 10}}\n",
        fmt::arg("dt", dt), fmt::arg("v", kV), fmt::arg("rho", kRho), fmt::arg("parts", parts),
        fmt::arg("k", kappa), fmt::arg("e", e),
        fmt::arg("geo", wall ? "geometry: [{model: plane}]\n" : ""));
}

Outcome impact(PluginRegistry& reg, bool wall, Real kappa, Real frac, bool explicit_dt, Real e,
               Real gap = 1e-9) {
    Params root =
        Params::from_string(scene_yaml(wall, kappa, frac, explicit_dt, e, gap), "<bench>");
    BuildOptions opt;
    auto scene = Scene::build(root, reg, opt);
    auto& P = scene->particles();
    Outcome o;
    o.dt = scene->dt();
    bool touched = false;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < 10000000; ++s) {
        scene->advance(1);
        const Real gap = wall ? P.x[0].y() - kR : (P.x[1] - P.x[0]).norm() - 2 * kR;
        if (gap < 0) {
            touched = true;
            o.dmax = std::max(o.dmax, -gap);
            o.steps_in += 1;
        } else if (touched) {
            break;
        }
    }
    o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.e_eff = wall ? P.v[0].y() / kV : (P.v[1] - P.v[0]).x() / kV;
    return o;
}

/// The outcome of one impact depends on where contact begins within a step: average the errors
/// over kPhases start offsets spread over one step of travel (RMS), as a user's many collisions do.
constexpr int kPhases = 8;
struct Stats {
    Real e_rms = 0, d_rms = 0, en_rms = 0, steps = 0, wall = 0, dt = 0;
};
Stats sweep_phases(PluginRegistry& reg, bool wall, Real kappa, Real frac, Real e, Real dref) {
    const Real dt = impact(reg, wall, kappa, frac, false, e).dt;
    Stats s;
    s.dt = dt;
    std::vector<Real> walls;
    for (int k = 0; k < kPhases; ++k) {
        const Real gap = 1e-9 + (k + 0.5) / kPhases * kV * dt;
        const Outcome o = impact(reg, wall, kappa, frac, false, e, gap);
        const Outcome el = impact(reg, wall, kappa, frac, false, 1.0, gap);
        s.e_rms += (o.e_eff - e) * (o.e_eff - e);
        s.d_rms += (o.dmax / dref - 1) * (o.dmax / dref - 1);
        s.en_rms += (el.e_eff * el.e_eff - 1) * (el.e_eff * el.e_eff - 1);
        s.steps += o.steps_in;
        walls.push_back(o.wall / std::max<Real>(1, o.steps_in));
    }
    s.e_rms = std::sqrt(s.e_rms / kPhases);
    s.d_rms = std::sqrt(s.d_rms / kPhases);
    s.en_rms = std::sqrt(s.en_rms / kPhases);
    s.steps /= kPhases;
    std::sort(walls.begin(), walls.end());
    s.wall = walls[walls.size() / 2]; // median wall time per step
    return s;
}

} // namespace

int accuracy(const std::vector<std::string>& args) {
    std::string out = "out/bench_accuracy";
    bool quick = false;
    for (std::size_t k = 0; k < args.size(); ++k) {
        if (args[k] == "--out" && k + 1 < args.size())
            out = args[++k];
        else if (args[k] == "--quick")
            quick = true;
        else
            throw ConfigError(fmt::format(
                "gmix bench accuracy: unknown argument '{}' (use --out DIR, --quick)", args[k]));
    }
    PluginRegistry reg;
    reg.scan(PluginRegistry::default_dirs());
    const std::vector<Real> fracs =
        quick ? std::vector<Real>{0.1, 0.4} : std::vector<Real>{0.05, 0.1, 0.2, 0.3, 0.4};
    const std::vector<Real> kappas =
        quick ? std::vector<Real>{1e-3} : std::vector<Real>{1e-4, 1e-3, 1e-2, 1.0};
    const Real e = 0.5;
    std::filesystem::create_directories(out);
    std::ofstream csv(out + "/accuracy.csv");
    csv << "case,stiffness_scale,rayleigh_fraction,dt_s,steps_per_collision,restitution_error,"
           "overlap_error,energy_error,"
           "steps_per_sim_second,relative_cost,wall_us_per_step\n";
    fmt::print("gmix bench accuracy: Hertz impacts at {} m/s, R = {} m, rho = {} kg/m^3, e = {}; "
               "errors are RMS over {} contact "
               "phases (energy error at e = 1), against a 0.005 x Rayleigh reference for the peak "
               "overlap\n",
               kV, kR, kRho, e, kPhases);
    fmt::print("{:<7} {:>8} {:>6} {:>10} {:>8} {:>11} {:>11} {:>11} {:>11} {:>9} {:>9}\n", "case",
               "kappa", "f_R", "dt [s]", "steps/c", "rms err e", "rms err d", "rms err E",
               "steps/s_sim", "cost", "us/step");
    // cost baseline: the paper's choice, 0.2 x Rayleigh at kappa = 1e-3
    const Real base_dt = impact(reg, true, 1e-3, 0.2, false, e).dt;
    for (const bool wall : {true, false}) {
        for (Real kappa : kappas) {
            // converged references at 0.005 x Rayleigh
            const Outcome ref = impact(reg, wall, kappa, 0.005, false, e);
            for (Real f : fracs) {
                const Stats o = sweep_phases(reg, wall, kappa, f, e, ref.dmax);
                const Real sps = 1.0 / o.dt;
                const Real cost = base_dt / o.dt;
                const Real us = 1e6 * o.wall;
                const char* name = wall ? "wall" : "pair";
                fmt::print("{:<7} {:>8.0e} {:>6.2f} {:>10.3e} {:>8.1f} {:>11.2e} {:>11.2e} "
                           "{:>11.2e} {:>11.3e} {:>9.3f} {:>9.3f}\n",
                           name, kappa, f, o.dt, o.steps, o.e_rms, o.d_rms, o.en_rms, sps, cost,
                           us);
                csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", name, kappa, f, o.dt,
                                   o.steps, o.e_rms, o.d_rms, o.en_rms, sps, cost, us);
            }
        }
    }
    csv.close();
    fmt::print("\nwrote {}/accuracy.csv; plot with: /usr/bin/python3 apps/bench/plot_accuracy.py "
               "{}/accuracy.csv {}/accuracy.png\n",
               out, out, out);
    fmt::print("cost = steps per simulated second relative to 0.2 x Rayleigh at stiffness_scale "
               "1e-3 (dt = {:.4g} s)\n",
               base_dt);
    return 0;
}

} // namespace gmix::bench
