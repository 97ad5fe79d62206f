#pragma once
// Prescribed motion of a geometry, for any geometry plugin to compose (header only):
//
//   motion_ = gmix::Motion::parse(p.child("motion", "..."));     // in the constructor
//   pose_ = motion_.at(t);                                       // in advance()
//   x_body = pose_.to_body(x); ... normal = pose_.R * n_body;    // in query()
//   velocity = pose_.velocity_of(q_body);                        // surface velocity there
//
// Rotation about an axis through a point: a constant rpm (optionally at rest until start_time
// and ramped linearly over spin_up seconds) or a piecewise-linear schedule {t: [...], rpm: [...]}
// (constant before the first and after the last point). Translation of
// the whole body (the axis moves with it): a piecewise-linear velocity schedule
// {t, vx, vy, vz} and/or a sinusoidal oscillation {amplitude, frequency, phase}. Angles and
// displacements are exact integrals computed from the time (never accumulated), so a run
// continued from a checkpoint is in the same pose.
#include <gmix/config/params.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace gmix {

/// Revolutions per minute to rad/s.
constexpr Real rpm_to_rad_per_s(Real rpm) {
    return rpm * 2 * std::numbers::pi / 60;
}

/// y(t) linear between points (t_k, y_k), constant before the first and after the last; and
/// its exact integral.
struct PiecewiseLinear {
    std::vector<Real> t{0}, y{0};
    Real value(Real x) const {
        if (x <= t.front()) return y.front();
        if (x >= t.back()) return y.back();
        const auto k =
            static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin() - 1);
        const Real f = (x - t[k]) / (t[k + 1] - t[k]);
        return y[k] + f * (y[k + 1] - y[k]);
    }
    /// The integral of value() from 0 to x.
    Real integral(Real x) const { return from_first(x) - from_first(0); }
    Real max_abs() const {
        Real m = 0;
        for (Real v : y) m = std::max(m, std::fabs(v));
        return m;
    }

private:
    Real from_first(Real x) const {
        const Real t0 = t.front();
        if (x <= t0) return y.front() * (x - t0);
        Real s = 0;
        for (std::size_t k = 0; k + 1 < t.size(); ++k) {
            const Real a = t[k], b = std::min(x, t[k + 1]);
            if (b <= a) break;
            const Real yb = y[k] + (b - a) / (t[k + 1] - a) * (y[k + 1] - y[k]);
            s += 0.5 * (y[k] + yb) * (b - a);
        }
        if (x > t.back()) s += y.back() * (x - t.back());
        return s;
    }
};

class Rotation {
public:
    struct Pose {
        Eigen::Matrix3d R = Eigen::Matrix3d::Identity(); // body -> world, about the axis point
        Vec3 omega{0, 0, 0};                             // angular velocity (rad/s)
        Real angle = 0;                                  // rad
    };

    /// Keys: axis (vec3, any length), point (m), rpm (constant; with start_time and spin_up) or
    /// rpm_schedule {t, rpm}.
    static Rotation parse(Params q) {
        Vec3 axis = q.get<Vec3>("axis", Vec3(0, 0, 1), any(), "rotation axis (any length)");
        const Vec3 point = q.get<Vec3>("point", Vec3::Zero(), any(), "a point on the axis (m)");
        if (!q.describing() && axis.norm() == 0) q.fail_key("axis", "must not be the zero vector");
        Rotation r;
        r.point_ = point;
        r.axis_ = q.describing() ? axis : Vec3(axis.normalized());
        if (q.has("rpm_schedule") || q.describing()) {
            Params sq = q.child("rpm_schedule", "speed schedule, linear between the points "
                                                "(instead of rpm)");
            const auto t = sq.get<std::vector<Real>>("t", any(), "times (s), increasing");
            const auto rpm = sq.get<std::vector<Real>>("rpm", any(), "speeds (rev/min)");
            if (!q.describing()) {
                if (t.empty() || t.size() != rpm.size())
                    sq.fail("t and rpm need the same number (>= 1) of entries");
                for (std::size_t k = 1; k < t.size(); ++k)
                    if (!(t[k] > t[k - 1])) sq.fail_key("t", "the times must increase");
                if (q.has("rpm") || q.has("start_time") || q.has("spin_up"))
                    q.fail("give rpm (with start_time, spin_up) or rpm_schedule, not both");
                r.w_.t = t;
                r.w_.y.clear();
                for (Real x : rpm) r.w_.y.push_back(rpm_to_rad_per_s(x));
                r.active_ = true;
                return r;
            }
        }
        const Real rpm = q.get<Real>("rpm", 0.0, any(), "constant speed (rev/min)");
        // read only when given, so that a config without them resolves as before
        const bool ramped = q.describing() || q.has("start_time") || q.has("spin_up");
        const Real start =
            ramped ? q.get<Real>("start_time", 0.0, ge(0), "at rest until this time (s), with rpm")
                   : 0.0;
        const Real spin_up =
            ramped ? q.get<Real>("spin_up", 0.0, ge(0),
                                 "the speed ramps linearly from 0 to rpm over this time (s)")
                   : 0.0;
        r = ramp(axis.norm() > 0 ? Vec3(axis.normalized()) : axis, point, rpm, start, spin_up);
        r.axis_ = q.describing() ? axis : r.axis_;
        r.active_ = q.has("rpm");
        if (!q.describing() && !r.active_ && (q.has("start_time") || q.has("spin_up")))
            q.fail_key(q.has("start_time") ? "start_time" : "spin_up",
                       "applies to a rotation: give rpm as well (or leave it out)");
        return r;
    }
    /// Turning at rpm about axis (unit) through point, at rest until start (s), the speed
    /// ramped linearly from 0 over spin_up (s): theta = Omega tau^2 / (2 T) during the ramp,
    /// Omega (tau - T / 2) after it (tau = t - start).
    static Rotation ramp(const Vec3& axis, const Vec3& point, Real rpm, Real start, Real spin_up) {
        Rotation r;
        r.axis_ = axis;
        r.point_ = point;
        r.w_.t = {start};
        r.w_.y = {rpm_to_rad_per_s(rpm)};
        r.ramp_ = true;
        r.start_ = start;
        r.spin_up_ = spin_up;
        r.active_ = true;
        return r;
    }
    bool active() const { return active_; }
    const Vec3& point() const { return point_; }
    const Vec3& axis() const { return axis_; }
    /// Angular speed (rad/s) at time t.
    Real speed(Real t) const {
        if (!ramp_) return w_.value(t);
        if (t < start_) return 0;
        const Real tau = t - start_, omega = w_.y.front();
        return tau < spin_up_ ? omega * tau / spin_up_ : omega;
    }
    /// Angle (rad) at time t: the integral of speed() from 0.
    Real angle(Real t) const {
        if (!ramp_) return w_.integral(t);
        const Real tau = std::max<Real>(0, t - start_), omega = w_.y.front();
        if (tau < spin_up_) return omega * tau * tau / (2 * spin_up_);
        return omega * (tau - 0.5 * spin_up_);
    }
    Real max_speed() const { return w_.max_abs(); }
    Pose at(Real t) const {
        Pose p;
        p.angle = angle(t);
        p.R = Eigen::AngleAxisd(p.angle, axis_).toRotationMatrix();
        p.omega = speed(t) * axis_;
        return p;
    }

private:
    Vec3 point_{0, 0, 0}, axis_{0, 0, 1};
    PiecewiseLinear w_; // rad/s; a ramp keeps its final speed in w_.y
    Real start_ = 0, spin_up_ = 0;
    bool active_ = false, ramp_ = false;
};

/// Translation of a body: a velocity schedule and/or a sinusoidal oscillation, summed.
class Translation {
public:
    /// Keys of the motion node: velocity_schedule {t, vx, vy, vz} (s, m/s), oscillation
    /// {amplitude (m, vec3), frequency (Hz), phase (rad)}: d(t) = A (sin(2 pi f t + phase) -
    /// sin(phase)), so the body is where it was placed at t = 0.
    static Translation parse(Params q) {
        Translation tr;
        if (q.has("velocity_schedule") || q.describing()) {
            Params sq = q.child("velocity_schedule", "translation velocity, linear between the "
                                                     "points, constant outside them");
            const auto t = sq.get<std::vector<Real>>("t", any(), "times (s), increasing");
            std::vector<Real> v[3];
            const char* names[3] = {"vx", "vy", "vz"};
            for (int c = 0; c < 3; ++c)
                v[c] = sq.get<std::vector<Real>>(names[c], std::vector<Real>{}, any(),
                                                 "velocity component (m/s); default all 0");
            if (!q.describing()) {
                if (t.empty()) sq.fail_key("t", "give at least one time (s)");
                for (std::size_t k = 1; k < t.size(); ++k)
                    if (!(t[k] > t[k - 1])) sq.fail_key("t", "the times must increase");
                for (int c = 0; c < 3; ++c) {
                    if (v[c].empty()) v[c].assign(t.size(), 0.0);
                    if (v[c].size() != t.size())
                        sq.fail_key(names[c], "needs one entry per time in t");
                    tr.v_[c].t = t;
                    tr.v_[c].y = v[c];
                }
                tr.active_ = true;
            }
        }
        if (q.has("oscillation") || q.describing()) {
            Params oq = q.child("oscillation", "sinusoidal translation");
            tr.amp_ = oq.get<Vec3>("amplitude", any(), "amplitude (m) per axis");
            tr.freq_ = oq.get<Real>("frequency", gt(0), "frequency (Hz)");
            tr.phase_ = oq.get<Real>("phase", 0.0, any(), "phase at t = 0 (rad)");
            if (!q.describing()) tr.active_ = true;
        }
        return tr;
    }
    bool active() const { return active_; }
    /// Displacement (m) at time t from the placed position.
    Vec3 displacement(Real t) const {
        Vec3 d(v_[0].integral(t), v_[1].integral(t), v_[2].integral(t));
        if (freq_ > 0) {
            const Real w = 2 * std::numbers::pi * freq_;
            d += amp_ * (std::sin(w * t + phase_) - std::sin(phase_));
        }
        return d;
    }
    /// Velocity (m/s) at time t.
    Vec3 velocity(Real t) const {
        Vec3 v(v_[0].value(t), v_[1].value(t), v_[2].value(t));
        if (freq_ > 0) {
            const Real w = 2 * std::numbers::pi * freq_;
            v += amp_ * (w * std::cos(w * t + phase_));
        }
        return v;
    }
    /// An upper bound of |velocity| over all times (m/s).
    Real max_speed() const {
        Real m = 0;
        for (std::size_t k = 0; k < v_[0].t.size(); ++k)
            m = std::max(m, Vec3(v_[0].y[k], v_[1].y[k], v_[2].y[k]).norm());
        return m + (freq_ > 0 ? 2 * std::numbers::pi * freq_ * amp_.norm() : 0.0);
    }

private:
    PiecewiseLinear v_[3];
    Vec3 amp_{0, 0, 0};
    Real freq_ = 0, phase_ = 0;
    bool active_ = false;
};

/// Rotation and translation of a body: x_world = point + shift(t) + R(t) (x_body - point).
class Motion {
public:
    struct Pose {
        Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
        Vec3 omega{0, 0, 0};    // angular velocity (rad/s)
        Real angle = 0;         // rad
        Vec3 shift{0, 0, 0};    // displacement of the body (m)
        Vec3 velocity{0, 0, 0}; // translational velocity (m/s)
        Vec3 point{0, 0, 0};    // the axis point as placed (m)
        Vec3 to_world(const Vec3& body) const { return point + shift + R * (body - point); }
        Vec3 to_body(const Vec3& world) const {
            return point + R.transpose() * (world - point - shift);
        }
        /// Velocity (m/s) of the material point at body position b (the body as placed).
        Vec3 velocity_of(const Vec3& b) const { return velocity + omega.cross(R * (b - point)); }
    };
    /// The keys of Rotation::parse and Translation::parse in one node.
    static Motion parse(Params q) {
        Motion m;
        m.rot_ = Rotation::parse(q);
        m.tr_ = Translation::parse(q);
        return m;
    }
    /// A rotation alone (e.g. from a geometry's shorthand keys).
    static Motion rotating(const Rotation& r) {
        Motion m;
        m.rot_ = r;
        return m;
    }
    bool active() const { return rot_.active() || tr_.active(); }
    const Rotation& rotation() const { return rot_; }
    const Translation& translation() const { return tr_; }
    Pose at(Real t) const {
        Pose p;
        const Rotation::Pose r = rot_.at(t);
        p.R = r.R;
        p.omega = r.omega;
        p.angle = r.angle;
        p.point = rot_.point();
        if (tr_.active()) {
            p.shift = tr_.displacement(t);
            p.velocity = tr_.velocity(t);
        }
        return p;
    }
    /// An upper bound of the speed of a body point within arm of the axis (m/s).
    Real max_speed(Real arm) const { return rot_.max_speed() * arm + tr_.max_speed(); }

private:
    Rotation rot_;
    Translation tr_;
};

} // namespace gmix
