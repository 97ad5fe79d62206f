// cylinder_shell: a concave cylinder about the z axis (inner surface) with optional flat end
// plates; three wall elements (shell, left plate, right plate). Fixed (the HSBR vessel), or
// moving (motion:): turning about its own axis (a rotating drum) and/or translating.
#include <gmix/geometry/moving.hpp>
#include <gmix/plugin/plugin.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace {
using namespace gmix;

class CylinderShell final : public MovingGeometry {
public:
    explicit CylinderShell(Params& p) {
        radius_ = p.get<Real>("radius", 0.067, gt(0), "inner radius (m)");
        z0_ = p.get<Real>("z_min", 0.0, any(), "left end (m)");
        z1_ = p.get<Real>("z_max", 0.15, any(), "right end (m)");
        plates_ = p.get<bool>("end_plates", true, any(), "flat end plates at z_min and z_max");
        if (!p.describing() && !(z1_ > z0_)) p.fail("z_max must exceed z_min");
        Params mp = p.child("motion", "rotation about the cylinder's own axis (a rotating drum: "
                                      "rpm or rpm_schedule {t, rpm}; axis [0, 0, 1], a point on "
                                      "it) and/or translation (velocity_schedule, oscillation)");
        set_motion(Motion::parse(mp));
        if (!p.describing() && motion().rotation().active()) {
            const Vec3& a = motion().rotation().axis();
            if (std::hypot(a.x(), a.y()) > 1e-12)
                mp.fail_key("axis", "cylinder_shell turns about its own axis only: give axis "
                                    "[0, 0, 1] (or leave it out)");
            if (std::hypot(motion().rotation().point().x(), motion().rotation().point().y()) > 0)
                mp.fail_key("point", "the axis of cylinder_shell passes through x = y = 0: give "
                                     "a point [0, 0, z] (or leave it out)");
        }
    }
    Real motion_arm() const override { return radius_; }
    Aabb bounds(Real) const override {
        return {Vec3(-radius_, -radius_, z0_), Vec3(radius_, radius_, z1_)};
    }
    int elements() const override { return plates_ ? 3 : 1; }
    std::string element_name(int e) const override {
        return e == 0 ? "shell" : e == 1 ? "left plate" : "right plate";
    }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        for (std::size_t k = 0; k < s.n; ++k) {
            const Vec3 x = to_body(s.x[k]);
            switch (s.element[k]) {
            case 0:
                shell_hit(x, h.distance[k], h.normal[k]);
                break;
            case 1:
                h.distance[k] = x.z() - z0_;
                h.normal[k] = Vec3(0, 0, 1);
                break;
            default:
                h.distance[k] = z1_ - x.z();
                h.normal[k] = Vec3(0, 0, -1);
            }
            if (moving()) { // the wall material at the contact point, the middle of the overlap
                h.velocity[k] =
                    pose().velocity_of(x - 0.5 * (s.radius[k] + h.distance[k]) * h.normal[k]);
                h.normal[k] = pose().R * h.normal[k];
            } else {
                h.velocity[k].setZero();
            }
        }
    }
    /// The shell is a tube of zero thickness from z_min to z_max: inside its length the distance
    /// is R - r (normal towards the axis); beyond an end (a cylinder lifted off a bed, or no end
    /// plates) the nearest point is the rim circle, and the normal points from it to the centre.
    void shell_hit(const Vec3& x, Real& dist, Vec3& normal) const {
        const Real r = std::hypot(x.x(), x.y());
        const Vec3 radial = r > 0 ? Vec3(x.x() / r, x.y() / r, 0) : Vec3(1, 0, 0);
        const Real dz = x.z() < z0_ ? x.z() - z0_ : x.z() > z1_ ? x.z() - z1_ : 0;
        if (dz == 0) {
            dist = radius_ - r;
            normal = -radial;
            return;
        }
        const Vec3 d = (r - radius_) * radial + Vec3(0, 0, dz); // rim point -> centre
        dist = d.norm();
        normal = d / dist;
    }
    bool surface_mesh(Mesh& m) const override {
        m.clear();
        m.add_cylinder(radius_, z0_, z1_, 48, plates_);
        for (auto& v : m.vertices) v = to_world(v);
        return true;
    }
    std::string report() const override {
        return fmt::format(
            "  cylinder_shell: R = {} m, z = [{}, {}] m, volume {:.5g} m^3, end plates {}{}",
            radius_, z0_, z1_, std::numbers::pi * radius_ * radius_ * (z1_ - z0_),
            plates_ ? "yes" : "no",
            moving() ? fmt::format(", moving (up to {:.4g} rad/s and {:.4g} m/s; fastest surface "
                                   "point {:.4g} m/s)",
                                   motion().rotation().max_speed(),
                                   motion().translation().max_speed(), max_surface_speed())
                     : "");
    }

private:
    Real radius_ = 0.067, z0_ = 0, z1_ = 0.15;
    bool plates_ = true;
};
} // namespace

GMIX_PLUGIN(
    "cylinder_shell", "0.1.0",
    GMIX_GEOMETRY(CylinderShell, "cylinder_shell",
                  "horizontal cylinder (concave inner shell) with optional end plates, fixed "
                  "or turning about its axis (rotating drum)"))
