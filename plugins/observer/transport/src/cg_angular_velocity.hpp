#pragma once
// cg_angular_velocity: coarse-grained cross-section fields and the mean angular velocity.
#include "transport.hpp"

#include <gmix/analysis/labels.hpp>
#include <gmix/fit/diffusion.hpp>
#include <gmix/fit/fit.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <numeric>

namespace gmix::transport {

class CgAngularVelocity final : public CheckpointFields<CgAngularVelocity> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit CgAngularVelocity(Params& p) {
        sched_.every_time = p.get<Real>("interval", 0.1, gt(0), "snapshot interval snap_dt (s)");
        sched_.at_end = false;
        t_label_key_.read(p, "labelling time t_L (s): t' = t - t_L");
        t_label_ = t_label_key_.value;
        sched_.from = t_label_;
        window_ = p.get<std::vector<Real>>("window", {0.0, 120.0}, any(),
                                           "time-average window [t'_start, t'_end] (s)");
        if (auto w = p.maybe<Real>("width", gt(0),
                                   "kernel width w (m); default: number-mean "
                                   "particle radius at the first snapshot"))
            width_ = *w;
        cells_ = p.get<int>("cells", 50, in_range(2, 2000),
                            "grid cells per direction (at most 2000: 4e6 cells)");
        R_ = p.get<Real>("radius", 0.067, gt(0), "half-width of the grid: vessel radius R_v (m)");
        L_ = p.get<Real>("length", 0.15, gt(0), "bed length L (m): fields are per unit length");
        r_ex_ =
            p.get<Real>("r_exclude", 0.01, ge(0),
                        "cells closer to the axis are left out of omega_mean: shaft radius (m)");
        phi_min_ = p.get<Real>("phi_min", 1e-3, ge(0), "velocity maps only where phi > this");
        if (auto d = p.maybe<Real>("d_large", gt(0), "large class for omega_p (m); default d_v75"))
            d_large_ = *d;
        direction_ = p.choice("direction", "auto", {"auto", "ccw", "cw", "none"},
                              "expected sense of rotation for the sign check (none: no check)");
        if (!p.describing() && (window_.size() != 2 || window_[0] > window_[1]))
            p.fail_key("window", "expected [start, end] in s with start <= end");
        if (!p.describing() && r_ex_ >= R_)
            p.fail_key("r_exclude", fmt::format("r_exclude = {} m leaves no cell inside the grid "
                                                "radius {} m; use the shaft radius",
                                                r_ex_, R_));
        where_ = p.where();
    }
    Schedule schedule() const override { return sched_; }
    void bind(const BindContext& ctx) override {
        t_label_key_.bind(ctx);
        t_label_ = t_label_key_.value;
        sched_.from = t_label_;
        geoms_ = ctx.geometries;
    }
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("width", s.width_);
        io("d_large", s.d_large_);
        io("mass_sum", s.mass_sum_);
        io("t_first", s.t_first_);
        io("t_last", s.t_last_);
        io("all_num", s.all_.num);
        io("all_mass", s.all_.mass);
        io("large_num", s.large_.num);
        io("large_mass", s.large_.mass);
        io("sign", s.sign_);
        io.group("grid", s.grid_);
    }
    std::string report() const override {
        return fmt::format("  {}: {} x {} coarse-graining grid (4 fields, {} bytes)", where_,
                           cells_, cells_, 4 * 8 * cells_ * cells_);
    }
    void sample(const SceneView& s, const StepInfo& info) override {
        const Real tp = info.t - t_label_;
        if (tp + 1e-12 < window_[0] || tp > window_[1] + 1e-12) return;
        const ParticleStore& P = s.particles();
        labels::id_order(P, order_); // sums in order of id: independent of the storage order
        if (grid_.cells() == 0) {
            Real rs = 0;
            std::vector<Real> r; // in id order, as every sum here
            r.reserve(P.size());
            for (std::size_t i : order_) {
                rs += P.radius[i];
                r.push_back(P.radius[i]);
            }
            if (!std::isfinite(width_)) width_ = r.empty() ? 1e-3 : rs / r.size();
            if (!std::isfinite(d_large_)) d_large_ = volume_quantile_diameter(r, 0.75);
            grid_ = CgGrid(cells_, R_, width_, L_);
            t_first_ = tp;
        }
        grid_.begin_snapshot();
        Real mass = 0;
        for (std::size_t i : order_) {
            const Real m = P.mass[i], V = 4.0 / 3.0 * std::numbers::pi * std::pow(P.radius[i], 3);
            grid_.add(P.x[i].x(), P.x[i].y(), m, V, P.v[i].x(), P.v[i].y());
            all_.add(P.x[i].x(), P.x[i].y(), m, P.v[i].x(), P.v[i].y());
            if (2 * P.radius[i] > d_large_)
                large_.add(P.x[i].x(), P.x[i].y(), m, P.v[i].x(), P.v[i].y());
            mass += m;
        }
        mass_sum_ += mass;
        t_last_ = tp;
        if (sign_ == 0 && direction_ != "none") {
            if (direction_ == "ccw")
                sign_ = 1;
            else if (direction_ == "cw")
                sign_ = -1;
            else if (geoms_)
                for (const Geometry* g : *geoms_)
                    if (const Real w = g->angular_velocity().z(); w != 0 && sign_ == 0)
                        sign_ = w > 0 ? 1 : -1;
        }
    }
    void finish(ResultSink& out) override {
        const std::size_t K = grid_.snapshots();
        out.attr("", "snapshots", static_cast<Real>(K));
        out.attr("", "t_label", t_label_);
        out.attr("", "width", width_);
        out.attr("", "cells", static_cast<Real>(cells_));
        out.attr("", "cell_size", grid_.cell_size());
        out.attr("", "radius", R_);
        out.attr("", "length", L_);
        out.attr("", "r_exclude", r_ex_);
        out.attr("", "window_start", t_first_);
        out.attr("", "window_end", t_last_);
        if (K == 0) {
            out.attr("", "message", std::string("no snapshot inside the window"));
            return;
        }
        const std::size_t nc = static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_);
        std::vector<Real> rho(nc), phi(nc), vx(nc, NAN), vy(nc, NAN), vt(nc, NAN), om(nc, NAN),
            xc(static_cast<std::size_t>(cells_));
        for (int i = 0; i < cells_; ++i) xc[static_cast<std::size_t>(i)] = grid_.centre(i);
        for (int j = 0; j < cells_; ++j)
            for (int i = 0; i < cells_; ++i) {
                const std::size_t c = grid_.idx(i, j);
                rho[c] = grid_.rho(c);
                phi[c] = grid_.phi(c);
                if (phi[c] <= phi_min_) continue;
                const Real x = grid_.centre(i), y = grid_.centre(j), r = std::hypot(x, y);
                vx[c] = grid_.px(c) / rho[c];
                vy[c] = grid_.py(c) / rho[c];
                if (r > 0) {
                    vt[c] = (x * vy[c] - y * vx[c]) / r;
                    om[c] = vt[c] / r;
                }
            }
        const std::size_t n = static_cast<std::size_t>(cells_);
        out.write("centres", xc);
        out.write("rho", rho, n);
        out.write("phi", phi, n);
        out.write("v_x", vx, n);
        out.write("v_y", vy, n);
        out.write("v_theta", vt, n);
        out.write("omega", om, n);
        const Real w = grid_.mean_omega(r_ex_);
        out.attr("", "omega_mean", w);
        out.attr("", "t_c", 2 * std::numbers::pi / std::abs(w));
        out.attr("", "omega_sign", static_cast<Real>(w > 0 ? 1 : w < 0 ? -1 : 0));
        out.attr("", "omega_p_all", all_.value());
        out.attr("", "omega_p_large", large_.value());
        out.attr("", "t_c_p_all", 2 * std::numbers::pi / std::abs(all_.value()));
        out.attr("", "t_c_p_large", 2 * std::numbers::pi / std::abs(large_.value()));
        out.attr("", "d_large", d_large_);
        out.attr("", "mass_in_field", grid_.total_mass());
        out.attr("", "mass_mean", mass_sum_ / static_cast<Real>(K));
        if (sign_ != 0) {
            out.attr("", "expected_sign", static_cast<Real>(sign_));
            out.attr("", "sign_check",
                     std::string((w > 0 ? 1 : -1) == sign_ ? "ok" : "opposite to the rotation"));
        }
        out.attr("", "units",
                 std::string("rho: kg/m^3; phi: -; v_*: m/s; omega*: rad/s; t_c*: s; maps are "
                             "[row j = y centre][column i = x centre], NaN where phi <= phi_min"));
    }

private:
    Schedule sched_;
    LabelTime t_label_key_;
    Real t_label_ = 0, width_ = NAN, R_ = 0.067, L_ = 0.15, r_ex_ = 0.01, phi_min_ = 1e-3,
         d_large_ = NAN, mass_sum_ = 0, t_first_ = NAN, t_last_ = NAN;
    int cells_ = 50, sign_ = 0;
    std::vector<Real> window_;
    std::string direction_, where_;
    CgGrid grid_;
    ParticleOmega all_, large_;
    std::vector<std::size_t> order_;
    const std::vector<Geometry*>* geoms_ = nullptr;
};

} // namespace gmix::transport
