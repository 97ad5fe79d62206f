#pragma once
// The base of every geometry moved by a prescribed gmix::Motion (header only). It owns the
// motion, the pose at the current time, advance(), the checkpoint state (the time; nothing for
// a geometry at rest) and the velocity getters the kernel and the observers read. A geometry
// plugin derives from it, sets its motion in the constructor and works in its body frame:
//
//   class Drum final : public gmix::MovingGeometry {
//       explicit Drum(Params& p) { set_motion(Motion::parse(p.child("motion", "..."))); }
//       Real motion_arm() const override { return radius_; }
//       void query(const SphereBatch& s, SurfaceHits& h) const override {
//           const Vec3 xb = to_body(s.x[k]); ...          // distance and normal in the body
//           h.normal[k] = pose().R * n_body;               // back to the world frame
//           h.velocity[k] = pose().velocity_of(contact_point_body);
//       }
//   };
#include <gmix/geometry/motion.hpp>
#include <gmix/io/state.hpp>
#include <gmix/scene/component.hpp>

namespace gmix {

class MovingGeometry : public Geometry {
public:
    /// The pose at t + dt, computed from the time (never accumulated).
    void advance(Real t, Real dt) override {
        t_ = t + dt;
        if (motion_.active()) pose_ = motion_.at(t_);
    }
    /// A moving geometry saves its time; one at rest has no state.
    void save_state(StateWriter& w) const override {
        if (motion_.active()) w.put_real("t", t_);
    }
    void load_state(const StateReader& r) override {
        if (!motion_.active()) return;
        t_ = r.real("t");
        pose_ = motion_.at(t_);
    }
    Real max_surface_speed() const override { return motion_.max_speed(motion_arm()); }
    Vec3 angular_velocity() const override { return pose_.omega; }
    Vec3 rotation_center() const override { return pose_.point + pose_.shift; }
    Vec3 translation_velocity() const override { return pose_.velocity; }

    const Motion& motion() const { return motion_; }
    const Motion::Pose& pose() const { return pose_; }
    bool moving() const { return motion_.active(); }
    /// The time of the current pose (s).
    Real time() const { return t_; }

protected:
    /// Sets the motion (in the constructor); the pose is that at the current time.
    void set_motion(Motion m) {
        motion_ = std::move(m);
        pose_ = motion_.at(t_);
    }
    /// The largest distance of a surface point from the rotation axis (m), for the fastest
    /// surface speed.
    virtual Real motion_arm() const = 0;
    /// World to body frame (the geometry as placed at t = 0) and back; identity at rest.
    Vec3 to_body(const Vec3& x) const { return motion_.active() ? pose_.to_body(x) : x; }
    Vec3 to_world(const Vec3& b) const { return motion_.active() ? pose_.to_world(b) : b; }

private:
    Motion motion_;
    Motion::Pose pose_;
    Real t_ = 0;
};

} // namespace gmix
