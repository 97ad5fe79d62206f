// plane: an infinite static wall; particles live on the side the normal points to.
#include <gmix/plugin/plugin.hpp>

namespace {
using namespace gmix;

class Plane final : public Geometry {
public:
    explicit Plane(Params& p) {
        point_ = p.get<Vec3>("point", Vec3::Zero(), any(), "a point on the plane (m)");
        Vec3 n = p.get<Vec3>("normal", Vec3(0, 1, 0), any(),
                             "normal towards the particles (any length, normalised)");
        if (!p.describing() && n.norm() == 0) p.fail_key("normal", "must not be the zero vector");
        normal_ = p.describing() ? n : Vec3(n.normalized());
    }
    Aabb bounds(Real) const override {
        Aabb b;
        b.lo = Vec3::Constant(-kInf);
        b.hi = Vec3::Constant(kInf);
        return b;
    }
    int elements() const override { return 1; }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        for (std::size_t k = 0; k < s.n; ++k) {
            h.distance[k] = (s.x[k] - point_).dot(normal_);
            h.normal[k] = normal_;
            h.velocity[k].setZero();
        }
    }

private:
    Vec3 point_, normal_;
};
} // namespace

GMIX_PLUGIN("plane", "0.1.0",
            GMIX_GEOMETRY(Plane, "plane", "infinite static plane wall (half-space)"))
