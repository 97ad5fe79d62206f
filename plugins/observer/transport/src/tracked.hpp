#pragma once
// The tracked set of the trajectory-based observers (cycle_time, cycle_dispersion,
// einstein_dispersion): common keys, the particles followed from t_label, and the quadrant
// counter shared by the two cycle observers.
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

/// Common keys and the tracked set of the trajectory-based observers (sections 3, 5, 6).
class Tracked : public Observer {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    Tracked(Params& p, Real default_interval, const char* what) {
        sched_.every_time = p.get<Real>("interval", default_interval, gt(0),
                                        std::string("sampling interval (s): ") + what);
        sched_.at_end = false; // keep the samples evenly spaced
        t_label_key_.read(p, "labelling time t_L (s): samples from t_L on, t' = t - t_L");
        t_label_ = t_label_key_.value;
        sched_.from = t_label_;
        size_class_ = p.choice("size_class", "large", {"large", "all"},
                               "tracked particles: large (d > d_large) or all");
        if (auto d = p.maybe<Real>("d_large", gt(0),
                                   "diameter threshold of the large class (m); default: d_v75 of "
                                   "the particles present at t_L (volume-weighted 75th "
                                   "percentile); HSBR: size_scale x 1123e-6"))
            d_large_ = *d;
        where_ = p.where();
    }
    Schedule schedule() const override { return sched_; }
    void bind(const BindContext& ctx) override {
        t_label_key_.bind(ctx);
        t_label_ = t_label_key_.value;
        sched_.from = t_label_;
        geoms_ = ctx.geometries;
        if (ctx.planned_radius) {
            planned_ = ctx.planned_radius->size();
            const Real d = std::isfinite(d_large_)
                               ? d_large_
                               : volume_quantile_diameter(*ctx.planned_radius, 0.75);
            planned_tracked_ = 0;
            Real d_max = 0;
            for (Real r : *ctx.planned_radius) {
                if (size_class_ == "all" || 2 * r > d) ++planned_tracked_;
                d_max = std::max(d_max, 2 * r);
            }
            if (planned_ > 0 && planned_tracked_ == 0)
                throw ConfigError(fmt::format("{}: d_large = {:.4g} m, but no particle of the run "
                                              "is larger (the largest: {:.4g} m); lower d_large "
                                              "or track size_class: all",
                                              where_, d, d_max));
        }
        t_end_ = ctx.t_end;
    }
    void sample(const SceneView& s, const StepInfo& info) override {
        if (info.t + 1e-12 < t_label_) return;
        const ParticleStore& P = s.particles();
        if (slot_.empty() && ids_.empty()) select(P, info.t);
        for (std::size_t i = 0; i < P.size(); ++i) {
            const auto id = static_cast<std::size_t>(P.id[i]);
            if (id >= slot_.size() || slot_[id] < 0) continue;
            on_particle(static_cast<std::size_t>(slot_[id]), P.id[i], info.t, P.x[i]);
        }
        end_sample(info.t);
    }

    /// The tracked set's checkpoint fields (each observer adds its own).
    template <class S, class IO>
    static void tracked_fields(S& s, IO& io) {
        io("d_large", s.d_large_);
        io("t_select", s.t_select_);
        io("slot", s.slot_);
        io("ids", s.ids_);
    }

protected:
    virtual void on_select(Real /*t*/) {}
    virtual void on_particle(std::size_t k, std::int64_t id, Real t, const Vec3& x) = 0;
    virtual void end_sample(Real /*t*/) {}

    void select(const ParticleStore& P, Real t) {
        std::vector<Real> r(P.radius.begin(), P.radius.end());
        if (!std::isfinite(d_large_)) d_large_ = volume_quantile_diameter(r, 0.75);
        std::int64_t maxid = 0;
        for (auto id : P.id) maxid = std::max(maxid, id);
        slot_.assign(static_cast<std::size_t>(maxid + 1), -1);
        for (std::size_t i = 0; i < P.size(); ++i)
            if (size_class_ == "all" || 2 * P.radius[i] > d_large_) {
                slot_[static_cast<std::size_t>(P.id[i])] = static_cast<std::int64_t>(ids_.size());
                ids_.push_back(P.id[i]);
            }
        t_select_ = t;
        on_select(t);
    }
    void write_common(ResultSink& out) const {
        out.attr("", "t_label", t_label_);
        out.attr("", "size_class", size_class_);
        out.attr("", "d_large", d_large_);
        out.attr("", "particles_tracked", static_cast<Real>(ids_.size()));
        out.attr("", "sampling_interval", sched_.every_time);
    }
    /// Rotation sign from the first geometry that turns about z (direction: auto).
    int resolve_direction(const std::string& dir, Real t) const {
        if (dir == "ccw") return 1;
        if (dir == "cw") return -1;
        if (geoms_)
            for (const Geometry* g : *geoms_) {
                const Real w = g->angular_velocity().z();
                if (w != 0) return w > 0 ? 1 : -1;
            }
        throw RuntimeError(fmt::format("{}: direction auto found no geometry rotating about z at "
                                       "t = {} s; set direction: ccw or cw",
                                       where_, t));
    }

    Schedule sched_;
    LabelTime t_label_key_;
    Real t_label_ = 0, d_large_ = NAN, t_select_ = NAN, t_end_ = 0;
    std::string size_class_, where_;
    std::vector<std::int64_t> slot_; // id -> tracked index or -1
    std::vector<std::int64_t> ids_;  // tracked index -> id
    const std::vector<Geometry*>* geoms_ = nullptr;
    std::size_t planned_ = 0, planned_tracked_ = 0;
};

/// Keys of the quadrant counter shared by cycle_time and cycle_dispersion.
struct CycleKeys {
    std::string direction;
    Real r_min = 0.005, cycle_start = NAN;
    void read(Params& p) {
        direction = p.choice("direction", "auto", {"auto", "ccw", "cw"},
                             "forward sense: from the rotating geometry (auto), or given");
        r_min = p.get<Real>("r_min", 0.005, ge(0),
                            "samples closer to the axis are skipped (m); spec: d_shaft / 4");
        if (auto c = p.maybe<Real>("cycle_start", ge(0),
                                   "first cycle mark at t >= this (s); "
                                   "default t_label"))
            cycle_start = *c;
    }
};

class CycleObserverBase : public Tracked {
public:
    CycleObserverBase(Params& p, const char* what) : Tracked(p, 0.02, what) { keys_.read(p); }
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        tracked_fields(s, io);
        io("sign", s.det_.sign);
        io("t_start", s.det_.t_start);
        io("r_min", s.det_.r_min);
        io("flagged", s.det_.flagged);
        io("forward", s.det_.forward);
        io("backward", s.det_.backward);
        io.rows("state", s.state_, [](auto& c, auto& col) {
            col("has", c.has);
            col("started", c.started);
            col("q", c.q);
            col("count", c.count);
            col("next", c.next);
            col("t", c.t);
            col("x", c.x);
            col("y", c.y);
            col("z", c.z);
            col("t_mark", c.t_mark);
            col("z_mark", c.z_mark);
        });
        io.rows("cycles", s.cycles_, [](auto& c, auto& col) {
            col("id", c.id);
            col("t_start", c.t_start);
            col("t_end", c.t_end);
            col("dz", c.dz);
        });
    }
    std::string report() const override {
        return fmt::format("  {}: quadrant state for {} of {} planned particles ({} bytes)", where_,
                           planned_tracked_, planned_, planned_tracked_ * sizeof(CycleState));
    }

protected:
    void on_select(Real t) override {
        det_.sign = resolve_direction(keys_.direction, t);
        det_.t_start = std::isfinite(keys_.cycle_start) ? keys_.cycle_start : t_label_;
        det_.r_min = keys_.r_min;
        state_.assign(ids_.size(), CycleState{});
    }
    void on_particle(std::size_t k, std::int64_t id, Real t, const Vec3& x) override {
        det_.add(state_[k], id, t, x.x(), x.y(), x.z(), cycles_);
    }
    void write_cycles(ResultSink& out) const {
        std::vector<Real> id, ts, te, d, dz;
        for (const auto& c : cycles_) {
            id.push_back(static_cast<Real>(c.id));
            ts.push_back(c.t_start - t_label_);
            te.push_back(c.t_end - t_label_);
            d.push_back(c.t_end - c.t_start);
            dz.push_back(c.dz);
        }
        out.write_table("cycles", {"id", "t_start", "t_end", "duration", "dz"},
                        {id, ts, te, d, dz});
        out.attr("cycles", "units",
                 std::string("t_start, t_end: s since t_label; duration: s; "
                             "dz: m (axial displacement over the cycle)"));
        out.attr("", "direction", std::string(det_.sign > 0 ? "ccw" : "cw"));
        out.attr("", "cycle_start", det_.t_start);
        out.attr("", "r_min", det_.r_min);
        out.attr("", "flagged_events", static_cast<Real>(det_.flagged));
        out.attr("", "forward_crossings", static_cast<Real>(det_.forward));
        out.attr("", "backward_crossings", static_cast<Real>(det_.backward));
    }
    CycleKeys keys_;
    CycleDetector det_;
    std::vector<CycleState> state_;
    std::vector<Cycle> cycles_;
};

} // namespace gmix::transport
