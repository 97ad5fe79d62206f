#pragma once
// einstein_dispersion: the axial dispersion D(dt) from the mean-removed mean square
// displacement.
#include "tracked.hpp"

namespace gmix::transport {

class EinsteinDispersion final : public CheckpointFields<EinsteinDispersion, Tracked> {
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
    explicit EinsteinDispersion(Params& p) : CheckpointFields(p, 0.02, "track_dt") {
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
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        tracked_fields(s, io);
        io("cur", s.cur_);
        io("z", s.z_);
        io("times", s.times_);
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

} // namespace gmix::transport
