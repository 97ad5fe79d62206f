// Circulation and transport observers: cycle_time,
// cycle_dispersion, einstein_dispersion, cg_angular_velocity and diffusion_model. The analysis
// itself lives in transport.hpp and gmix/fit/diffusion.hpp; these classes only gather samples.
#include "transport.hpp"

#include <gmix/analysis/labels.hpp>
#include <gmix/fit/diffusion.hpp>
#include <gmix/fit/fit.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <numeric>

namespace {
using namespace gmix;
using namespace gmix::transport;

/// Volume-weighted quantile of the diameters (e.g. d_v75).
Real volume_quantile_diameter(const std::vector<Real>& radius, Real q) {
    std::vector<std::size_t> idx(radius.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return radius[a] < radius[b]; });
    Real tot = 0;
    for (Real r : radius) tot += r * r * r;
    Real acc = 0;
    for (std::size_t i : idx) {
        acc += radius[i] * radius[i] * radius[i];
        if (acc >= q * tot) return 2 * radius[i];
    }
    return radius.empty() ? NAN : 2 * radius[idx.back()];
}

/// Common keys and the tracked set of the trajectory-based observers (sections 3, 5, 6).
class Tracked : public Observer {
public:
    Tracked(Params& p, Real default_interval, const char* what) {
        sched_.every_time = p.get<Real>("interval", default_interval, gt(0),
                                        std::string("sampling interval (s): ") + what);
        sched_.at_end = false; // keep the samples evenly spaced
        t_label_ = p.get<Real>("t_label", 0.0, ge(0),
                               "labelling time t_L (s): samples from t_L on, t' = t - t_L");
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

    bool checkpointable() const override { return true; }
    void save_state(StateWriter& w) const override {
        w.put_real("d_large", d_large_);
        w.put_real("t_select", t_select_);
        w.put("slot", slot_);
        w.put("ids", ids_);
        save_extra(w);
    }
    void load_state(const StateReader& r) override {
        d_large_ = r.real("d_large");
        t_select_ = r.real("t_select");
        slot_ = r.ints("slot");
        ids_ = r.ints("ids");
        load_extra(r);
    }

protected:
    virtual void save_extra(StateWriter&) const {}
    virtual void load_extra(const StateReader&) {}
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
    void save_extra(StateWriter& w) const override {
        w.put_int("sign", det_.sign);
        w.put_real("t_start", det_.t_start);
        w.put_real("r_min", det_.r_min);
        w.put("counters", std::vector<std::int64_t>{static_cast<std::int64_t>(det_.flagged),
                                                    static_cast<std::int64_t>(det_.forward),
                                                    static_cast<std::int64_t>(det_.backward)});
        std::vector<std::int64_t> si;
        std::vector<Real> sr;
        for (const CycleState& c : state_) {
            si.insert(si.end(), {c.has ? 1 : 0, c.started ? 1 : 0, c.q, c.count, c.next});
            sr.insert(sr.end(), {c.t, c.x, c.y, c.z, c.t_mark, c.z_mark});
        }
        w.put("state_int", si);
        w.put("state_real", sr);
        std::vector<std::int64_t> cid;
        std::vector<Real> cr;
        for (const Cycle& c : cycles_) {
            cid.push_back(c.id);
            cr.insert(cr.end(), {c.t_start, c.t_end, c.dz});
        }
        w.put("cycle_id", cid);
        w.put("cycle_real", cr);
    }
    void load_extra(const StateReader& r) override {
        det_.sign = static_cast<int>(r.integer("sign"));
        det_.t_start = r.real("t_start");
        det_.r_min = r.real("r_min");
        const auto cnt = r.ints("counters");
        if (cnt.size() != 3) r.fail("counters", "expected 3 values");
        det_.flagged = static_cast<std::uint64_t>(cnt[0]);
        det_.forward = static_cast<std::uint64_t>(cnt[1]);
        det_.backward = static_cast<std::uint64_t>(cnt[2]);
        const auto si = r.ints("state_int");
        const auto sr = r.reals("state_real");
        if (si.size() % 5 || sr.size() != si.size() / 5 * 6)
            r.fail("state_int", "inconsistent quadrant state");
        state_.assign(si.size() / 5, CycleState{});
        for (std::size_t k = 0; k < state_.size(); ++k) {
            CycleState& c = state_[k];
            c.has = si[5 * k] != 0;
            c.started = si[5 * k + 1] != 0;
            c.q = static_cast<int>(si[5 * k + 2]);
            c.count = si[5 * k + 3];
            c.next = si[5 * k + 4];
            c.t = sr[6 * k];
            c.x = sr[6 * k + 1];
            c.y = sr[6 * k + 2];
            c.z = sr[6 * k + 3];
            c.t_mark = sr[6 * k + 4];
            c.z_mark = sr[6 * k + 5];
        }
        const auto cid = r.ints("cycle_id");
        const auto cr = r.reals("cycle_real");
        if (cr.size() != 3 * cid.size()) r.fail("cycle_real", "inconsistent cycle list");
        cycles_.resize(cid.size());
        for (std::size_t k = 0; k < cid.size(); ++k)
            cycles_[k] = Cycle{cid[k], cr[3 * k], cr[3 * k + 1], cr[3 * k + 2]};
    }
    CycleKeys keys_;
    CycleDetector det_;
    std::vector<CycleState> state_;
    std::vector<Cycle> cycles_;
};

class CycleTime final : public CycleObserverBase {
public:
    explicit CycleTime(Params& p) : CycleObserverBase(p, "track_dt, at most blade period / 20") {
        hist_bins_ = p.get<int>("histogram_bins", 40, gt(0), "bins of the cycle-time histogram");
    }
    void finish(ResultSink& out) override {
        write_common(out);
        write_cycles(out);
        const CycleStats s = cycle_stats(cycles_);
        out.attr("", "cycles", static_cast<Real>(s.cycles));
        out.attr("", "particles_with_cycle", static_cast<Real>(s.particles_with_cycle));
        out.attr("", "mean", s.mean);
        out.attr("", "median", s.median);
        out.attr("", "sd", s.sd);
        out.attr("", "sigma_mean",
                 s.cycles > 1 ? s.sd / std::sqrt(static_cast<Real>(s.cycles)) : NAN);
        // histogram on [0, max duration]
        std::vector<Real> edges(static_cast<std::size_t>(hist_bins_) + 1, 0),
            counts(static_cast<std::size_t>(hist_bins_), 0);
        Real top = 0;
        for (const auto& c : cycles_) top = std::max(top, c.t_end - c.t_start);
        top = top > 0 ? top * (1 + 1e-9) : 1;
        for (std::size_t b = 0; b < edges.size(); ++b)
            edges[b] = top * static_cast<Real>(b) / hist_bins_;
        for (const auto& c : cycles_) {
            const auto b = static_cast<std::size_t>((c.t_end - c.t_start) / top * hist_bins_);
            counts[std::min(b, counts.size() - 1)] += 1;
        }
        out.write("histogram/edges", edges);
        out.write("histogram/counts", counts);
        out.attr("", "units",
                 std::string("mean, median, sd, sigma_mean: s (count-weighted: "
                             "every cycle counts once)"));
    }

private:
    int hist_bins_ = 40;
};

class CycleDispersionObs final : public CycleObserverBase {
public:
    explicit CycleDispersionObs(Params& p) : CycleObserverBase(p, "track_dt") {}
    void finish(ResultSink& out) override {
        write_common(out);
        write_cycles(out);
        const CycleDispersion d = cycle_dispersion(cycles_);
        out.attr("", "cycles", static_cast<Real>(d.cycles));
        out.attr("", "mean_dz", d.mean_dz);
        out.attr("", "Dc", d.Dc);
        out.attr("", "sigma_Dc", d.sigma_Dc);
        out.attr("", "mean_cycle_time", d.mean_cycle_time);
        out.attr("", "D", d.D_si);
        out.attr("", "sigma_D", d.sigma_D_si);
        out.attr("", "units",
                 std::string("Dc, sigma_Dc: m^2/cycle; D, sigma_D: m^2/s (Dc / mean "
                             "cycle time); mean_dz: m; mean_cycle_time: s"));
    }
};

class EinsteinDispersion final : public Tracked {
public:
    void bind(const BindContext& ctx) override {
        Tracked::bind(ctx);
        const Real record = ctx.t_end - t_label_ - t_skip_;
        // a warning, not an error: a shortened trial run of a production config is common;
        // the result then holds D = NaN with this reason
        if (std::isfinite(ctx.t_end) && ctx.t_end > 0 && lag_s_ > record)
            fmt::print(stderr,
                       "gmix: warning: {}: einstein_dt = {} s is longer than the record of "
                       "{:.4g} s (end - t_label - t_skip): D will be NaN; lower einstein_dt or "
                       "run longer\n",
                       where_, lag_s_, record);
    }
    explicit EinsteinDispersion(Params& p) : Tracked(p, 0.02, "track_dt") {
        t_skip_ = p.get<Real>("t_skip", 0.0, ge(0), "windows start at t_label + t_skip (s)");
        lag_s_ = p.get<Real>("einstein_dt", 50.0, gt(0), "the reported window Delta t (s)");
        nonover_ = p.choice("window_stride", "track_dt", {"track_dt", "non_overlapping"},
                            "window starts every sample, or every Delta t") == "non_overlapping";
        per_decade_ = p.get<int>("sweep_per_decade", 20, ge(0),
                                 "sweep points per decade of Delta t (0: no sweep)");
        alpha_range_ = p.get<std::vector<Real>>("alpha_range", {25.0, 100.0}, any(),
                                                "Delta t range of the MSD exponent fit (s)");
        L_ = p.get<Real>("length", 0.15, gt(0), "bed length L for the confinement check (m)");
        confined_fit_ = p.get<bool>(
            "confined_fit", true, any(),
            "fit D of bounded diffusion in the bed length to the MSD sweep and report it as D "
            "(needs the sweep); false: D is the fixed-Delta t value");
        confined_range_ =
            p.get<std::vector<Real>>("confined_range", {}, any(),
                                     "Delta t range of the confined fit (s); default: alpha_range");
        if (!p.describing() && (alpha_range_.size() != 2 || alpha_range_[0] >= alpha_range_[1]))
            p.fail_key("alpha_range", "expected [low, high] in s with low < high");
        if (confined_range_.empty()) confined_range_ = alpha_range_;
        if (!p.describing() &&
            (confined_range_.size() != 2 || confined_range_[0] >= confined_range_[1]))
            p.fail_key("confined_range", "expected [low, high] in s with low < high");
    }
    std::string report() const override {
        const Real span = std::max<Real>(0, t_end_ - t_label_ - t_skip_);
        const std::size_t samples = static_cast<std::size_t>(span / sched_.every_time) + 1;
        return fmt::format("  {}: axial tracks of {} of {} planned particles x {} samples "
                           "({:.1f} MB, float)",
                           where_, planned_tracked_, planned_, samples,
                           4e-6 * static_cast<double>(planned_tracked_ * samples));
    }
    void on_particle(std::size_t k, std::int64_t, Real t, const Vec3& x) override {
        if (t + 1e-12 < t_label_ + t_skip_) return;
        cur_[k] = static_cast<float>(x.z());
    }
    void end_sample(Real t) override {
        if (t + 1e-12 < t_label_ + t_skip_) return;
        if (!times_.empty() && t <= times_.back() + 1e-12) return;
        times_.push_back(t);
        z_.insert(z_.end(), cur_.begin(), cur_.end());
        std::fill(cur_.begin(), cur_.end(), std::numeric_limits<float>::quiet_NaN());
    }
    void on_select(Real) override {
        cur_.assign(ids_.size(), std::numeric_limits<float>::quiet_NaN());
    }
    void save_extra(StateWriter& w) const override {
        w.put("cur", cur_);
        w.put("z", z_);
        w.put("times", times_);
    }
    void load_extra(const StateReader& r) override {
        cur_ = r.floats("cur");
        z_ = r.floats("z");
        times_ = r.reals("times");
    }
    void finish(ResultSink& out) override {
        write_common(out);
        const std::size_t S = times_.size(), Np = ids_.size();
        // particle-major tracks; particles missing from any sample are left out
        std::vector<float> z;
        std::size_t used = 0;
        for (std::size_t i = 0; i < Np; ++i) {
            bool ok = true;
            for (std::size_t k = 0; k < S && ok; ++k) ok = std::isfinite(z_[k * Np + i]);
            if (!ok) continue;
            for (std::size_t k = 0; k < S; ++k) z.push_back(z_[k * Np + i]);
            ++used;
        }
        const Real dts = S > 1 ? (times_.back() - times_.front()) / static_cast<Real>(S - 1) : NAN;
        out.attr("", "particles_used", static_cast<Real>(used));
        out.attr("", "samples", static_cast<Real>(S));
        out.attr("", "track_dt", dts);
        out.attr("", "t_a", S ? times_.front() - t_label_ : NAN);
        out.attr("", "t_b", S ? times_.back() - t_label_ : NAN);
        out.attr("", "length", L_);
        out.attr("", "window_stride", std::string(nonover_ ? "non_overlapping" : "track_dt"));
        auto stride = [&](std::size_t lag) { return nonover_ ? lag : std::size_t{1}; };
        const auto lag = static_cast<std::size_t>(std::llround(lag_s_ / dts));
        EinsteinPoint e;
        if (S > 1 && lag >= 1 && lag < S) e = einstein(z, used, S, dts, lag, stride(lag));
        out.attr("", "einstein_dt", e.dt);
        // the paper's estimator: MSD / (2 Delta t) at the one window Delta t
        out.attr("", "D_fixed_dt", e.D);
        out.attr("", "sigma_D_fixed_dt", e.sigma_D);
        out.attr("", "msd", e.msd);
        out.attr("", "mean_dz", e.mean_dz);
        out.attr("", "windows", static_cast<Real>(e.windows));
        out.attr("", "msd_over_L2_6", e.msd / (L_ * L_ / 6));
        out.attr("", "D_confinement_bound", L_ * L_ / (12 * e.dt));
        auto report_fixed = [&](const std::string& why) {
            out.attr("", "D", e.D);
            out.attr("", "sigma_D", e.sigma_D);
            out.attr("", "estimator", std::string("fixed_dt"));
            if (!why.empty()) out.attr("", "estimator_note", why);
        };
        if (!std::isfinite(e.D))
            out.attr("", "message",
                     fmt::format("einstein_dt = {} s does not fit in the record of {} s", lag_s_,
                                 S > 1 ? times_.back() - times_.front() : 0.0));
        if (per_decade_ == 0 || S < 3) {
            report_fixed(confined_fit_ ? "no MSD sweep (sweep_per_decade 0 or too few samples)"
                                       : "");
            return;
        }
        std::vector<Real> sdt, sD, sSE, sMSD, sRatio, sW;
        std::vector<std::vector<double>> per;
        for (std::size_t l : sweep_lags(S, per_decade_)) {
            per.emplace_back();
            const EinsteinPoint q =
                einstein(z, used, S, dts, l, stride(l), confined_fit_ ? &per.back() : nullptr);
            sdt.push_back(q.dt);
            sD.push_back(q.D);
            sSE.push_back(q.sigma_D);
            sMSD.push_back(q.msd);
            sRatio.push_back(q.msd / (L_ * L_ / 6));
            sW.push_back(static_cast<Real>(q.windows));
        }
        out.write_table("sweep", {"dt", "D", "sigma_D", "msd", "msd_over_L2_6", "windows"},
                        {sdt, sD, sSE, sMSD, sRatio, sW});
        out.attr("sweep", "units", std::string("dt: s; D, sigma_D: m^2/s; msd: m^2"));
        std::vector<Real> fx, fy;
        for (std::size_t k = 0; k < sdt.size(); ++k)
            if (sdt[k] > alpha_range_[0] && sdt[k] < alpha_range_[1] && sMSD[k] > 0) {
                fx.push_back(sdt[k]);
                fy.push_back(sMSD[k]);
            }
        const fit::PowerLawFit a = fit::fit_power_law(fx, fy);
        out.attr("", "alpha", a.alpha);
        out.attr("", "sigma_alpha", a.sigma_alpha);
        out.attr("", "alpha_points", static_cast<Real>(a.n));
        out.attr("", "alpha_status", std::string(fit::status_name(a.status)));
        out.attr("", "alpha_range_low", alpha_range_[0]);
        out.attr("", "alpha_range_high", alpha_range_[1]);
        if (!confined_fit_) {
            report_fixed("");
            return;
        }
        const ConfinedFit c =
            confined_fit(sdt, per, L_, confined_range_[0], confined_range_[1], e.D);
        out.attr("", "confined_D", c.D);
        out.attr("", "sigma_confined_D", c.sigma_D);
        out.attr("", "confined_points", static_cast<Real>(c.points));
        out.attr("", "confined_status", std::string(fit::status_name(c.status)));
        out.attr("", "confined_range_low", confined_range_[0]);
        out.attr("", "confined_range_high", confined_range_[1]);
        if (!std::isfinite(c.D) || c.points < 2) {
            report_fixed(fmt::format("the confined fit failed ({} sweep points in [{}, {}] s)",
                                     c.points, confined_range_[0], confined_range_[1]));
            return;
        }
        out.attr("", "D", c.D);
        out.attr("", "sigma_D", c.sigma_D);
        out.attr("", "estimator", std::string("confined_fit"));
    }

private:
    Real t_skip_ = 0, lag_s_ = 50, L_ = 0.15;
    bool nonover_ = false, confined_fit_ = true;
    int per_decade_ = 20;
    std::vector<Real> alpha_range_, confined_range_;
    std::vector<float> cur_, z_; // z_: sample-major while recording
    std::vector<Real> times_;
};

class CgAngularVelocity final : public Observer {
public:
    explicit CgAngularVelocity(Params& p) {
        sched_.every_time = p.get<Real>("interval", 0.1, gt(0), "snapshot interval snap_dt (s)");
        sched_.at_end = false;
        t_label_ = p.get<Real>("t_label", 0.0, ge(0), "labelling time t_L (s): t' = t - t_L");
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
    void bind(const BindContext& ctx) override { geoms_ = ctx.geometries; }
    bool checkpointable() const override { return true; }
    void save_state(StateWriter& w) const override {
        w.put("scalars", std::vector<Real>{width_, d_large_, mass_sum_, t_first_, t_last_, all_.num,
                                           all_.mass, large_.num, large_.mass});
        w.put_int("sign", sign_);
        StateWriter g = w.sub("grid");
        grid_.save(g);
    }
    void load_state(const StateReader& r) override {
        const auto s = r.reals("scalars");
        if (s.size() != 9) r.fail("scalars", "expected 9 values");
        width_ = s[0];
        d_large_ = s[1];
        mass_sum_ = s[2];
        t_first_ = s[3];
        t_last_ = s[4];
        all_.num = s[5];
        all_.mass = s[6];
        large_.num = s[7];
        large_.mass = s[8];
        sign_ = static_cast<int>(r.integer("sign"));
        grid_.load(r.sub("grid"));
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

/// Uses, in finish(), the results of the axial lacey observer and of dispersion observers that
/// finished before it (list it after them).
/// The mixing time the diffusion model predicts for D (tm of the exponential fit to the model
/// curve, t99 of the model), with sigma_tm = tm sigma_D / D (the model scales as L^2 / D).
void put_prediction(ResultSink& out, const std::string& g, const fit::DiffusionModel& m, Real D,
                    Real sigma_D) {
    const fit::DiffusionPrediction p = fit::predict_mixing(m, D);
    out.attr(g, "tm_pred", p.tm);
    out.attr(g, "sigma_tm_pred", p.tm * sigma_D / D);
    out.attr(g, "t0_pred", p.t0);
    out.attr(g, "t99_pred", p.t99);
}

class DiffusionModelObs final : public Observer {
public:
    explicit DiffusionModelObs(Params& p) {
        lacey_ = p.get<std::string>("lacey", "lacey_axial", any(),
                                    "name of the axial lacey observer (listed before this one)");
        disp_ = p.get<std::vector<std::string>>(
            "dispersion", {}, any(),
            "names of dispersion observers (einstein_dispersion, cycle_dispersion) whose D is "
            "compared with the DEM curve");
        L_ = p.get<Real>("length", 0.15, gt(0), "bed length L (m)");
        if (auto f = p.maybe<Real>("red_fraction", in_range_open_lo(0, 1),
                                   "f (z_s = f L); default: the lacey observer's "
                                   "label_red_mass_fraction, else 0.5"))
            f_ = *f;
        bin_avg_ = p.choice("model_sampling", "centre", {"centre", "bin_average"},
                            "model f_i at bin centres or averaged over the bin") == "bin_average";
        do_fit_ = p.get<bool>("fit", true, any(), "fit D to the DEM curve");
        t_max_ = p.get<Real>("fit_end", kInf, gt(0), "use t' <= this in the fit and RMS (s)");
        where_ = p.where();
    }
    Schedule schedule() const override {
        Schedule s;
        s.every_steps = std::numeric_limits<std::int64_t>::max() / 4;
        s.at_start = false;
        s.at_end = false;
        return s;
    }
    void sample(const SceneView&, const StepInfo&) override {}
    /// The observers it reads must exist, be of the right kind and finish before it: checked
    /// before the run, so that a wrong name cannot waste it.
    void bind(const BindContext& ctx) override {
        if (!ctx.observers || ctx.self_observer < 0) return;
        const auto& obs = *ctx.observers;
        auto find = [&](const std::string& name) -> int {
            for (std::size_t k = 0; k < obs.size(); ++k)
                if (obs[k].first == name) return static_cast<int>(k);
            return -1;
        };
        auto listed = [&](const char* model) {
            std::vector<std::string> v;
            for (const auto& [n, m] : obs)
                if (m == model) v.push_back(n);
            return v.empty() ? std::string("none") : fmt::format("{}", fmt::join(v, ", "));
        };
        const int l = find(lacey_);
        if (l < 0 || obs[static_cast<std::size_t>(l)].second != "lacey")
            throw ConfigError(fmt::format("{}: 'lacey: {}' names no lacey observer (lacey "
                                          "observers: {})",
                                          where_, lacey_, listed("lacey")));
        if (l > ctx.self_observer)
            throw ConfigError(fmt::format("{}: the lacey observer '{}' is listed after "
                                          "diffusion_model; list diffusion_model after it",
                                          where_, lacey_));
        for (const auto& d : disp_) {
            const int k = find(d);
            const bool ok =
                k >= 0 && (obs[static_cast<std::size_t>(k)].second == "einstein_dispersion" ||
                           obs[static_cast<std::size_t>(k)].second == "cycle_dispersion");
            if (!ok)
                throw ConfigError(fmt::format(
                    "{}: 'dispersion' names '{}', which is no einstein_dispersion or "
                    "cycle_dispersion observer (those: {}, {})",
                    where_, d, listed("einstein_dispersion"), listed("cycle_dispersion")));
            if (k > ctx.self_observer)
                throw ConfigError(fmt::format("{}: the dispersion observer '{}' is listed after "
                                              "diffusion_model; list diffusion_model after it",
                                              where_, d));
        }
    }
    /// Works on the other observers' results in finish(): no state of its own.
    bool checkpointable() const override { return true; }
    void finish(ResultSink& out) override {
        const std::string lg = "/observers/" + lacey_;
        if (!out.has(lg + "/t"))
            throw RuntimeError(fmt::format(
                "{}: no results of the lacey observer '{}' (name it in 'lacey:' and list "
                "diffusion_model after it)",
                where_, lacey_));
        fit::DiffusionModel m;
        m.L = L_;
        m.bins = static_cast<int>(out.read_attr_real(lg, "bins"));
        m.s_minus_1 = out.read_attr_string(lg, "denominator") != "S";
        m.bin_average = bin_avg_;
        m.f = std::isfinite(f_) ? f_
              : out.has(lg, "label_red_mass_fraction")
                  ? out.read_attr_real(lg, "label_red_mass_fraction")
                  : 0.5;
        if (out.read_attr_string(lg, "mode") != "axial")
            throw RuntimeError(fmt::format("{}: lacey observer '{}' is not axial", where_, lacey_));
        // the curves cover every sample from t_L on; the fit and the RMS use t' <= fit_end
        std::vector<Real> ta, Ma, t, M;
        {
            const auto t0 = out.read(lg + "/t"), M0 = out.read(lg + "/M");
            for (std::size_t k = 0; k < t0.size(); ++k) {
                if (t0[k] < 0) continue;
                ta.push_back(t0[k]);
                Ma.push_back(M0[k]);
                if (t0[k] <= t_max_) {
                    t.push_back(t0[k]);
                    M.push_back(M0[k]);
                }
            }
        }
        out.attr("", "lacey", lacey_);
        out.attr("", "bins", static_cast<Real>(m.bins));
        out.attr("", "denominator", std::string(m.s_minus_1 ? "S-1" : "S"));
        out.attr("", "red_fraction", m.f);
        out.attr("", "length", m.L);
        out.attr("", "model_sampling", std::string(bin_avg_ ? "bin_average" : "centre"));
        out.attr("", "fit_end", t_max_);
        std::vector<std::string> names{"t", "M_dem"};
        std::vector<std::vector<Real>> cols{ta, Ma};
        for (const auto& d : disp_) {
            const std::string g = "/observers/" + d;
            if (!out.has(g, "D"))
                throw RuntimeError(fmt::format(
                    "{}: no D from the dispersion observer '{}' (list diffusion_model after it)",
                    where_, d));
            const Real D = out.read_attr_real(g, "D");
            std::vector<Real> c(ta.size());
            for (std::size_t k = 0; k < ta.size(); ++k) c[k] = fit::diffusion_lacey(m, ta[k], D);
            names.push_back("M_" + d);
            cols.push_back(c);
            out.attr("predictions/" + d, "D", D);
            out.attr("predictions/" + d, "rms", fit::diffusion_rms(m, t, M, D));
            const Real sD = out.has(g, "sigma_D") ? out.read_attr_real(g, "sigma_D") : NAN;
            put_prediction(out, "predictions/" + d, m, D, sD);
        }
        if (do_fit_) {
            const fit::DiffusionFit f = fit::fit_diffusion(m, t, M);
            out.attr("fit", "status", std::string(fit::status_name(f.status)));
            out.attr("fit", "message", f.message);
            out.attr("fit", "D", f.D);
            out.attr("fit", "sigma_D", f.sigma_D);
            put_prediction(out, "fit", m, f.D, f.sigma_D);
            out.attr("fit", "s2", f.s2);
            out.attr("fit", "rms", f.rms);
            out.attr("fit", "R2", f.r2);
            out.attr("fit", "n_points", static_cast<Real>(f.n));
            if (f.status == fit::Status::converged) {
                std::vector<Real> c(ta.size());
                for (std::size_t k = 0; k < ta.size(); ++k)
                    c[k] = fit::diffusion_lacey(m, ta[k], f.D);
                names.push_back("M_fit");
                cols.push_back(c);
            }
        }
        out.write_table("curves", names, cols);
        out.attr("", "units", std::string("t: s since t_label; D, sigma_D: m^2/s; M: -"));
    }

private:
    std::string lacey_, where_;
    std::vector<std::string> disp_;
    Real L_ = 0.15, f_ = NAN, t_max_ = kInf;
    bool bin_avg_ = false, do_fit_ = true;
};

} // namespace

GMIX_PLUGIN(
    "transport", "0.1.0",
    GMIX_OBSERVER(CycleTime, "cycle_time",
                  "cycle time of particles around the shaft by quadrant crossings: every cycle, "
                  "mean, median, histogram"),
    GMIX_OBSERVER(CycleDispersionObs, "cycle_dispersion",
                  "axial dispersion per circulation cycle (m^2/cycle and m^2/s)"),
    GMIX_OBSERVER(EinsteinDispersion, "einstein_dispersion",
                  "axial dispersion D(dt) from the mean-removed MSD, sweep, exponent and "
                  "confinement check"),
    GMIX_OBSERVER(CgAngularVelocity, "cg_angular_velocity",
                  "coarse-grained xy fields (rho, phi, v, v_theta, omega) and the mass-weighted "
                  "mean angular velocity"),
    GMIX_OBSERVER(DiffusionModelObs, "diffusion_model",
                  "1-D diffusion model of the axial Lacey curve: predictions from measured D and "
                  "the fit of D"))
