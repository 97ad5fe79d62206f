// Angle-of-repose observers, the measurements of the material calibration (docs/calibration.md):
//   heap_angle  the static angle of a heap on a floor (e.g. left by lifting a filled cylinder),
//               from a straight fit of its surface profile in every azimuth sector;
//   drum_angle  the dynamic angle of the free surface of a bed in a rotating drum, from a
//               straight fit over the middle of its chord, averaged over the samples.
// "Up" is against gravity; the geometry of the fits is in surface.hpp.
#include "surface.hpp"

#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace {
using namespace gmix;

/// A unit vector against gravity (+z without gravity).
Vec3 up_of(const SceneView& s) {
    const Vec3 g = s.gravity();
    return g.norm() > 0 ? Vec3(-g.normalized()) : Vec3(0, 0, 1);
}

/// Two unit vectors spanning the plane normal to u.
std::pair<Vec3, Vec3> plane_basis(const Vec3& u) {
    const Vec3 seed = std::fabs(u.x()) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    const Vec3 e1 = (seed - seed.dot(u) * u).normalized();
    return {e1, u.cross(e1)};
}

void fit_range(Params& p, Real& lo, Real& hi, const char* what) {
    const auto r = p.get<std::vector<Real>>("fit_range", std::vector<Real>{lo, hi}, any(), what);
    if (p.describing()) return;
    if (r.size() != 2 || !(r[0] >= 0 && r[0] < r[1] && r[1] <= 1))
        p.fail_key("fit_range", "give two fractions 0 <= lo < hi <= 1, e.g. [0.2, 0.8]");
    lo = r[0];
    hi = r[1];
}

Real bin_width_of(Real key, const ParticleStore& P) {
    if (key > 0) return key;
    Real rmax = 0;
    for (std::size_t a = 0; a < P.size(); ++a) rmax = std::max(rmax, P.radius[a]);
    return 2 * rmax;
}

class HeapAngle final : public CheckpointFields<HeapAngle> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit HeapAngle(Params& p) : sched_(parse_schedule(p, 1000)) {
        center_ = p.get<Vec3>("center", Vec3::Zero(), any(),
                              "a point of the floor under the heap's apex (m)");
        in_.sectors = p.get<int>("sectors", 8, in_range(1, 360),
                                 "azimuth sectors, each fitted on its own (all azimuths)");
        bin_ = p.get<Real>("bin_width", 0.0, ge(0),
                           "radial bin of the surface profile (m); 0: the largest diameter");
        fit_range(p, in_.fit_lo, in_.fit_hi,
                  "heights, as fractions of the apex height, between which the profile is fitted");
        v_settled_ = p.get<Real>("settled_speed", 1e-3, gt(0),
                                 "the heap counts as settled below this max speed (m/s)");
        sched_.from = p.get<Real>("from", 0.0, ge(0), "first sample time (s)");
        sched_.from_key = "from";
    }
    Schedule schedule() const override { return sched_; }
    void sample(const SceneView& s, const StepInfo& info) override {
        if (info.t < sched_.from) return;
        const ParticleStore& P = s.particles();
        const Vec3 up = up_of(s);
        const auto [e1, e2] = plane_basis(up);
        repose::HeapInput in = in_;
        in.bin_width = bin_width_of(bin_, P);
        Real vmax = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            const Vec3 d = P.x[a] - center_;
            const Real x = d.dot(e1), y = d.dot(e2);
            in.rho.push_back(std::hypot(x, y));
            in.phi.push_back(std::atan2(y, x));
            in.top.push_back(d.dot(up) + P.radius[a]);
            vmax = std::max(vmax, P.v[a].norm());
        }
        last_ = repose::heap(in);
        t_.push_back(info.t);
        angle_.push_back(last_.angle_deg);
        sd_.push_back(last_.sd_deg);
        height_.push_back(last_.height);
        vmax_.push_back(vmax);
    }
    void finish(ResultSink& out) override {
        out.write_table("", {"t", "angle_deg", "sd_deg", "height", "max_speed"},
                        {t_, angle_, sd_, height_, vmax_});
        out.write_table("", {"sector_deg"}, {last_.sector_deg});
        const bool settled = !vmax_.empty() && vmax_.back() < v_settled_;
        const Real sem = last_.fitted > 1 ? last_.sd_deg / std::sqrt(Real(last_.fitted)) : NAN;
        out.attr("", "angle_deg", last_.angle_deg);
        out.attr("", "sd_deg", last_.sd_deg);
        out.attr("", "sigma_angle_deg", sem);
        out.attr("", "sectors_fitted", Real(last_.fitted));
        out.attr("", "height", last_.height);
        out.attr("", "foot_radius", last_.foot_radius);
        out.attr("", "settled", std::string(settled ? "yes" : "no"));
        out.attr("", "final_max_speed", vmax_.empty() ? NAN : vmax_.back());
        out.attr("", "units",
                 std::string("t: s, angle_deg, sd_deg: degree, height, foot_radius: "
                             "m, max_speed: m/s"));
        fmt::print("heap_angle: {:.2f} deg (sd {:.2f} over {} sectors), apex {:.4g} m, foot "
                   "radius {:.4g} m, final max speed {:.3g} m/s ({}settled)\n",
                   last_.angle_deg, last_.sd_deg, last_.fitted, last_.height, last_.foot_radius,
                   vmax_.empty() ? NAN : vmax_.back(), settled ? "" : "NOT ");
    }
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("t", s.t_);
        io("angle", s.angle_);
        io("sd", s.sd_);
        io("height", s.height_);
        io("vmax", s.vmax_);
    }

private:
    Schedule sched_;
    Vec3 center_{0, 0, 0};
    repose::HeapInput in_;
    Real bin_ = 0, v_settled_ = 1e-3;
    repose::HeapResult last_; // the final state's fit (sampled again after a restart)
    std::vector<Real> t_, angle_, sd_, height_, vmax_;
};

class DrumAngle final : public CheckpointFields<DrumAngle> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit DrumAngle(Params& p) : sched_(parse_schedule(p, 1000)) {
        axis_ = p.get<Vec3>("axis", Vec3(0, 0, 1), any(), "the drum's axis (any length)");
        if (!p.describing() && axis_.norm() == 0) p.fail_key("axis", "must not be the zero vector");
        if (!p.describing()) axis_.normalize();
        center_ = p.get<Vec3>("center", Vec3::Zero(), any(), "a point on the drum's axis (m)");
        bin_ = p.get<Real>("bin_width", 0.0, ge(0),
                           "bin of the surface profile along the chord (m); 0: the largest "
                           "diameter");
        fit_range(p, lo_, hi_, "the part of the chord, as fractions of its width, that is fitted");
        sched_.from = p.get<Real>("average_from", 0.0, ge(0),
                                  "first sample (s): the drum turns at its speed and the flow "
                                  "is continuous from here on");
        sched_.from_key = "average_from";
    }
    Schedule schedule() const override { return sched_; }
    void sample(const SceneView& s, const StepInfo& info) override {
        if (info.t < sched_.from) return; // the schedule starts at t = 0; the answer at from
        const ParticleStore& P = s.particles();
        Vec3 v = up_of(s);
        v = v - v.dot(axis_) * axis_;
        if (!(v.norm() > 1e-12)) return; // gravity along the axis: no free surface to fit
        v.normalize();
        const Vec3 h = axis_.cross(v);
        std::vector<Real> sc(P.size()), top(P.size());
        for (std::size_t a = 0; a < P.size(); ++a) {
            const Vec3 d = P.x[a] - center_;
            sc[a] = d.dot(h);
            top[a] = d.dot(v) + P.radius[a];
        }
        const auto r = repose::drum(sc, top, bin_width_of(bin_, P), lo_, hi_);
        t_.push_back(info.t);
        angle_.push_back(r.angle_deg);
        sigma_.push_back(r.sigma_deg);
        chord_.push_back(r.chord);
    }
    /// Mean over the samples, and its standard error from 5 consecutive blocks (the samples of
    /// a flowing surface are correlated; block means much less so).
    void finish(ResultSink& out) override {
        std::vector<Real> a;
        for (Real x : angle_)
            if (std::isfinite(x)) a.push_back(x);
        const auto n = a.size();
        Real mean = NAN, sd = NAN, sem = NAN;
        if (n > 0) {
            mean = 0;
            for (Real x : a) mean += x / Real(n);
        }
        if (n > 1) {
            Real s2 = 0;
            for (Real x : a) s2 += (x - mean) * (x - mean);
            sd = std::sqrt(s2 / Real(n - 1));
            sem = sd / std::sqrt(Real(n));
        }
        if (n >= 10) sem = block_error(a, 5);
        out.write_table("", {"t", "angle_deg", "sigma_fit_deg", "chord"},
                        {t_, angle_, sigma_, chord_});
        out.attr("", "angle_deg", mean);
        out.attr("", "sd_deg", sd);
        out.attr("", "sigma_angle_deg", sem);
        out.attr("", "samples", Real(n));
        out.attr("", "units",
                 std::string("t: s, angle_deg, sigma_fit_deg, sd_deg: degree, "
                             "chord: m"));
        fmt::print("drum_angle: {:.2f} deg +- {:.2f} (sd {:.2f} over {} samples)\n", mean, sem, sd,
                   n);
    }
    static Real block_error(const std::vector<Real>& a, std::size_t blocks) {
        const std::size_t m = a.size() / blocks;
        std::vector<Real> b(blocks, 0);
        for (std::size_t k = 0; k < blocks; ++k)
            for (std::size_t i = 0; i < m; ++i) b[k] += a[k * m + i] / Real(m);
        Real mb = 0, s2 = 0;
        for (Real x : b) mb += x / Real(blocks);
        for (Real x : b) s2 += (x - mb) * (x - mb);
        return std::sqrt(s2 / Real(blocks - 1) / Real(blocks));
    }
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("t", s.t_);
        io("angle", s.angle_);
        io("sigma", s.sigma_);
        io("chord", s.chord_);
    }

private:
    Schedule sched_;
    Vec3 axis_{0, 0, 1}, center_{0, 0, 0};
    Real bin_ = 0, lo_ = 0.2, hi_ = 0.8;
    std::vector<Real> t_, angle_, sigma_, chord_;
};
} // namespace

GMIX_PLUGIN("repose", "0.1.0",
            GMIX_OBSERVER(HeapAngle, "heap_angle",
                          "static angle of repose of a heap (surface fit per azimuth sector)"),
            GMIX_OBSERVER(DrumAngle, "drum_angle",
                          "dynamic angle of repose in a rotating drum (free-surface fit)"))
