#pragma once
// Prescribed rotation of a geometry about a fixed axis, for any geometry plugin to compose:
//
//   motion_ = gmix::Rotation::parse(p.child("motion", "..."));   // in the constructor
//   const gmix::Rotation::Pose pose = motion_.at(t);             // rotation matrix, omega
//
// The speed is a constant rpm or a piecewise-linear schedule {t: [...], rpm: [...]} (constant
// before the first and after the last point); the angle is its exact integral, computed from the
// time (never accumulated), so a run continued from a checkpoint is in the same pose.
#include <gmix/config/params.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace gmix {

class Rotation {
public:
    struct Pose {
        Eigen::Matrix3d R = Eigen::Matrix3d::Identity(); // body -> world, about the axis point
        Vec3 omega{0, 0, 0};                             // angular velocity (rad/s)
        Real angle = 0;                                  // rad
    };

    /// Keys: axis (vec3, any length), point (m), rpm (constant) or rpm_schedule {t, rpm}.
    static Rotation parse(Params q) {
        Rotation r;
        Vec3 axis = q.get<Vec3>("axis", Vec3(0, 0, 1), any(), "rotation axis (any length)");
        r.point_ = q.get<Vec3>("point", Vec3::Zero(), any(), "a point on the axis (m)");
        if (!q.describing() && axis.norm() == 0) q.fail_key("axis", "must not be the zero vector");
        r.axis_ = q.describing() ? axis : Vec3(axis.normalized());
        if (q.has("rpm_schedule")) {
            Params sq = q.child("rpm_schedule", "speed schedule, linear between the points");
            const auto t = sq.get<std::vector<Real>>("t", any(), "times (s), increasing");
            const auto rpm = sq.get<std::vector<Real>>("rpm", any(), "speeds (rev/min)");
            if (!q.describing()) {
                if (t.empty() || t.size() != rpm.size())
                    sq.fail("t and rpm need the same number (>= 1) of entries");
                for (std::size_t k = 1; k < t.size(); ++k)
                    if (!(t[k] > t[k - 1])) sq.fail_key("t", "the times must increase");
                if (q.has("rpm")) q.fail("give rpm or rpm_schedule, not both");
                r.t_ = t;
                r.w_.clear();
                for (Real x : rpm) r.w_.push_back(x * 2 * std::numbers::pi / 60);
            }
        } else {
            const Real rpm = q.get<Real>("rpm", 0.0, any(), "constant speed (rev/min)");
            r.t_ = {0};
            r.w_ = {rpm * 2 * std::numbers::pi / 60};
        }
        r.active_ = q.has("rpm") || q.has("rpm_schedule");
        return r;
    }
    bool active() const { return active_; }
    const Vec3& point() const { return point_; }
    const Vec3& axis() const { return axis_; }
    /// Angular speed (rad/s) at time t.
    Real speed(Real t) const {
        if (t <= t_.front()) return w_.front();
        if (t >= t_.back()) return w_.back();
        const auto k =
            static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1);
        const Real f = (t - t_[k]) / (t_[k + 1] - t_[k]);
        return w_[k] + f * (w_[k + 1] - w_[k]);
    }
    /// Angle (rad) at time t: the integral of speed() from 0.
    Real angle(Real t) const { return integral(t) - integral(0); }
    Real max_speed() const {
        Real m = 0;
        for (Real w : w_) m = std::max(m, std::fabs(w));
        return m;
    }
    Pose at(Real t) const {
        Pose p;
        p.angle = angle(t);
        p.R = Eigen::AngleAxisd(p.angle, axis_).toRotationMatrix();
        p.omega = speed(t) * axis_;
        return p;
    }

private:
    /// Integral of the speed from t_.front() to t (negative before it).
    Real integral(Real t) const {
        const Real t0 = t_.front();
        if (t <= t0) return w_.front() * (t - t0);
        Real s = 0;
        for (std::size_t k = 0; k + 1 < t_.size(); ++k) {
            const Real a = t_[k], b = std::min(t, t_[k + 1]);
            if (b <= a) break;
            const Real wb = w_[k] + (b - a) / (t_[k + 1] - a) * (w_[k + 1] - w_[k]);
            s += 0.5 * (w_[k] + wb) * (b - a);
        }
        if (t > t_.back()) s += w_.back() * (t - t_.back());
        return s;
    }
    Vec3 point_{0, 0, 0}, axis_{0, 0, 1};
    std::vector<Real> t_{0}, w_{0};
    bool active_ = false;
};

} // namespace gmix
