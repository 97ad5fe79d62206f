// plane: an infinite wall, static or moving with a prescribed constant velocity; particles
// live on the side the normal points to.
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
        velocity_ = p.get<Vec3>("velocity", Vec3::Zero(), any(),
                                "prescribed velocity of the plane (m/s): the normal part moves "
                                "it, the in-plane part is a surface (belt) velocity");
    }
    void advance(Real t, Real dt) override { t_ = t + dt; }
    void save_state(StateWriter& w) const override { w.put_real("t", t_); }
    void load_state(const StateReader& r) override { t_ = r.real("t"); }
    Real max_surface_speed() const override { return velocity_.norm(); }
    Aabb bounds(Real) const override {
        Aabb b;
        b.lo = Vec3::Constant(-kInf);
        b.hi = Vec3::Constant(kInf);
        return b;
    }
    int elements() const override { return 1; }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        const Vec3 p = point_ + velocity_ * t_; // position from time, never accumulated
        for (std::size_t k = 0; k < s.n; ++k) {
            h.distance[k] = (s.x[k] - p).dot(normal_);
            h.normal[k] = normal_;
            h.velocity[k] = velocity_;
        }
    }

private:
    Vec3 point_, normal_, velocity_;
    Real t_ = 0;
};
} // namespace

GMIX_PLUGIN(
    "plane", "0.1.0",
    GMIX_GEOMETRY(Plane, "plane",
                  "infinite plane wall (half-space), static or moving at constant velocity"))
