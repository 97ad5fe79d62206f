// cylinder_shell: the fixed vessel, a concave cylinder about the z axis (inner surface) with
// optional flat end plates; three wall elements (shell, left plate, right plate).
#include <gmix/plugin/plugin.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace {
using namespace gmix;

class CylinderShell final : public Geometry {
public:
    explicit CylinderShell(Params& p) {
        radius_ = p.get<Real>("radius", 0.067, gt(0), "inner radius (m)");
        z0_ = p.get<Real>("z_min", 0.0, any(), "left end (m)");
        z1_ = p.get<Real>("z_max", 0.15, any(), "right end (m)");
        plates_ = p.get<bool>("end_plates", true, any(), "flat end plates at z_min and z_max");
        if (!p.describing() && !(z1_ > z0_)) p.fail("z_max must exceed z_min");
    }
    Aabb bounds(Real) const override {
        return {Vec3(-radius_, -radius_, z0_), Vec3(radius_, radius_, z1_)};
    }
    int elements() const override { return plates_ ? 3 : 1; }
    std::string element_name(int e) const override {
        return e == 0 ? "shell" : e == 1 ? "left plate" : "right plate";
    }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        for (std::size_t k = 0; k < s.n; ++k) {
            const Vec3& x = s.x[k];
            h.velocity[k].setZero();
            switch (s.element[k]) {
            case 0: {
                const Real r = std::hypot(x.x(), x.y());
                h.distance[k] = radius_ - r;
                h.normal[k] = r > 0 ? Vec3(-x.x() / r, -x.y() / r, 0) : Vec3(-1, 0, 0);
                break;
            }
            case 1:
                h.distance[k] = x.z() - z0_;
                h.normal[k] = Vec3(0, 0, 1);
                break;
            default:
                h.distance[k] = z1_ - x.z();
                h.normal[k] = Vec3(0, 0, -1);
            }
        }
    }
    bool surface_mesh(Mesh& m) const override {
        m.clear();
        m.add_cylinder(radius_, z0_, z1_, 48, plates_);
        return true;
    }
    std::string report() const override {
        return fmt::format(
            "  cylinder_shell: R = {} m, z = [{}, {}] m, volume {:.5g} m^3, end plates {}", radius_,
            z0_, z1_, std::numbers::pi * radius_ * radius_ * (z1_ - z0_), plates_ ? "yes" : "no");
    }

private:
    Real radius_ = 0.067, z0_ = 0, z1_ = 0.15;
    bool plates_ = true;
};
} // namespace

GMIX_PLUGIN(
    "cylinder_shell", "0.1.0",
    GMIX_GEOMETRY(CylinderShell, "cylinder_shell",
                  "fixed horizontal cylinder (concave inner shell) with optional end plates"))
