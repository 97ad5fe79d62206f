// mesh: a wall from an STL file (ASCII or binary), placed by a scale, a rotation and a
// translation, static or rotating about an axis. Each patch (triangles meeting at less than the
// feature angle) is one element: at most one contact per patch, and one contact where patches
// meet at a convex edge or corner.
#include "trimesh.hpp"

#include <gmix/geometry/moving.hpp>
#include <gmix/plugin/plugin.hpp>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <numbers>

namespace {
using namespace gmix;

Eigen::Matrix3d rotation_xyz(const Vec3& deg) {
    const Vec3 r = deg * std::numbers::pi / 180;
    return (Eigen::AngleAxisd(r.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(r.y(), Vec3::UnitY()) *
            Eigen::AngleAxisd(r.x(), Vec3::UnitX()))
        .toRotationMatrix();
}

class MeshWall final : public MovingGeometry {
public:
    explicit MeshWall(Params& p) {
        const std::string f = p.get<std::string>(
            "file", any(), "STL file (ASCII or binary), relative to the config file");
        scale_ = p.get<Real>("scale", 1.0, gt(0),
                             "factor from the file's units to m (e.g. 0.001 for a file in mm)");
        rot_deg_ = p.get<Vec3>("rotation_deg", Vec3::Zero(), any(),
                               "rotation about x, then y, then z (degrees), after scaling");
        shift_ = p.get<Vec3>("translation", Vec3::Zero(), any(), "translation (m), applied last");
        feature_ = p.get<Real>("feature_angle_deg", 30.0, in_range(0, 90),
                               "neighbouring triangles whose normals differ by less than this "
                               "form one patch, one contact element (degrees)");
        side_memory_ = p.get<bool>(
            "side_memory", true, any(),
            "a contact over a face keeps the side of the surface it started on: a particle "
            "pushed past the surface is pushed back, never out of the far side (thin walls)");
        set_motion(Motion::parse(p.child(
            "motion", "prescribed motion: rotation {axis, point, rpm or rpm_schedule {t, rpm}} "
                      "and/or translation (velocity_schedule {t, vx, vy, vz}, oscillation "
                      "{amplitude, frequency, phase}); the mesh as placed is its pose at t = 0")));
        if (p.describing()) return;
        std::filesystem::path fp(f);
        if (fp.is_relative() && p.file().find('<') == std::string::npos)
            fp = std::filesystem::path(p.file()).parent_path() / fp;
        try {
            m_ = read_stl(fp.string());
            const Eigen::Matrix3d R = rotation_xyz(rot_deg_);
            for (Vec3& x : m_.v) x = R * (scale_ * x) + shift_;
            Aabb box;
            for (const Vec3& x : m_.v) box.expand(x);
            const Real size = (box.hi - box.lo).norm();
            m_.build(feature_, 1e-14 * size * size);
        } catch (const ConfigError& e) {
            p.fail_key("file", e.what());
        }
        for (const auto& b : m_.patch_box) {
            box_.expand(b.lo);
            box_.expand(b.hi);
        }
        for (const Vec3& x : m_.v) {
            const Vec3 r = x - motion().rotation().point();
            reach_ = std::max(reach_, r.norm());
            arm_ = std::max(arm_, r.cross(motion().rotation().axis()).norm());
        }
    }
    Real motion_arm() const override { return arm_; }
    Aabb bounds(Real) const override {
        if (!moving()) return box_;
        Aabb b; // every orientation lies within the reach of the (moving) axis point
        b.expand(rotation_center() - Vec3::Constant(reach_));
        b.expand(rotation_center() + Vec3::Constant(reach_));
        return b;
    }
    int elements() const override { return static_cast<int>(m_.patches.size()); }
    std::string element_name(int e) const override { return fmt::format("patch {}", e); }
    bool element_bounds(int e, Aabb& b) const override {
        const Aabb& body = m_.patch_box[static_cast<std::size_t>(e)];
        if (!moving()) {
            b = body;
            return true;
        }
        b = Aabb{}; // the corners of the body box in the current pose
        for (int c = 0; c < 8; ++c)
            b.expand(
                to_world(Vec3(c & 1 ? body.hi.x() : body.lo.x(), c & 2 ? body.hi.y() : body.lo.y(),
                              c & 4 ? body.hi.z() : body.lo.z())));
        return true;
    }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        for (std::size_t k = 0; k < s.n; ++k) {
            const auto e = static_cast<std::int32_t>(s.element[k]);
            // in the body frame (the mesh as placed at t = 0)
            const Vec3 x = to_body(s.x[k]);
            // nothing nearer than radius + margin matters: the search stops there
            const Real reach = s.radius[k] + s.margin;
            const TriMesh::Nearest nn = m_.nearest(static_cast<std::size_t>(e), x, reach * reach);
            if (nn.tri < 0) {
                h.distance[k] = reach;
                h.normal[k] = Vec3::UnitZ();
                h.velocity[k] = Vec3::Zero();
                continue;
            }
            const Real best = nn.d2;
            const Closest& c = nn.c;
            const std::int32_t tri = nn.tri;
            const Real d = std::sqrt(best);
            // a contact at a feature shared with a patch that owns it: reported as just not
            // touching, so the pair stays a candidate and takes over when ownership changes
            h.distance[k] = c.region != 0 && owned_elsewhere(x, e, tri, c.region, best)
                                ? std::max(d, s.radius[k])
                                : d;
            Vec3 nb = d > 0 ? Vec3((x - c.q) / d) : m_.patch_normal(static_cast<std::size_t>(tri));
            // side memory: the side of the face is taken when the contact starts over a face;
            // over a face on the other side later, the particle is pushed back (the distance
            // counts as negative), so a thin wall is never crossed
            if (std::uint8_t* mem = side_memory_ && s.memory ? s.memory + k : nullptr;
                mem && c.region == 0 && d > 0 && h.distance[k] < s.radius[k]) {
                const int now = nb.dot(m_.patch_normal(static_cast<std::size_t>(tri))) < 0 ? -1 : 1;
                if (!(*mem & kSideKnown))
                    *mem |= static_cast<std::uint8_t>(kSideKnown | (now < 0 ? kSideNeg : 0));
                else if (now != ((*mem & kSideNeg) ? -1 : 1)) {
                    nb = -nb;
                    h.distance[k] = -d;
                }
            }
            if (moving()) {
                h.normal[k] = pose().R * nb;
                // the wall material at the contact point, the middle of the overlap (as the
                // analytic agitator takes it)
                const Real dist = h.distance[k] < 0 ? h.distance[k] : d;
                h.velocity[k] = pose().velocity_of(x - 0.5 * (s.radius[k] + dist) * nb);
            } else {
                h.normal[k] = nb;
                h.velocity[k] = Vec3::Zero();
            }
        }
    }
    bool surface_mesh(Mesh& out) const override {
        out.vertices.resize(m_.v.size());
        for (std::size_t k = 0; k < m_.v.size(); ++k) out.vertices[k] = to_world(m_.v[k]);
        out.triangles.assign(m_.t.begin(), m_.t.end());
        return true;
    }
    std::string report() const override {
        return fmt::format("mesh: {} triangles, {} vertices, {} patches (feature angle {} deg), "
                           "{} open edges, {} edges with disagreeing normals; box ({:.4g}, "
                           "{:.4g}, {:.4g})-({:.4g}, {:.4g}, {:.4g}) m; side memory {}",
                           m_.t.size(), m_.v.size(), m_.patches.size(), feature_, m_.open_edges,
                           m_.flipped_edges, box_.lo.x(), box_.lo.y(), box_.lo.z(), box_.hi.x(),
                           box_.hi.y(), box_.hi.z(), side_memory_ ? "on" : "off") +
               (motion().rotation().active()
                    ? fmt::format("; rotating about ({:.4g}, {:.4g}, {:.4g}) through ({:.4g}, "
                                  "{:.4g}, {:.4g}) m, up to {:.4g} rad/s",
                                  motion().rotation().axis().x(), motion().rotation().axis().y(),
                                  motion().rotation().axis().z(), motion().rotation().point().x(),
                                  motion().rotation().point().y(), motion().rotation().point().z(),
                                  motion().rotation().max_speed())
                    : "") +
               (motion().translation().active() ? fmt::format("; translating at up to {:.4g} m/s",
                                                              motion().translation().max_speed())
                                                : "") +
               (moving() ? fmt::format("; fastest surface point {:.4g} m/s", max_surface_speed())
                         : "");
    }
    const TriMesh& mesh() const { return m_; }

private:
    /// The closest point of patch e lies on an edge or vertex of triangle tri: the contact
    /// belongs to another patch at that feature if that patch is nearer, or as near and lower.
    bool owned_elsewhere(const Vec3& x, std::int32_t e, std::int32_t tri, int region,
                         Real d2) const {
        const auto& v = m_.t[static_cast<std::size_t>(tri)];
        auto other = [&](std::int32_t o) {
            if (o < 0 || m_.patch_of[static_cast<std::size_t>(o)] == e) return false;
            const auto& w = m_.t[static_cast<std::size_t>(o)];
            const Real d2o =
                (x - closest_on_triangle(x, m_.v[w[0]], m_.v[w[1]], m_.v[w[2]]).q).squaredNorm();
            const Real tol = 1e-9 * d2 + 1e-300;
            if (d2o < d2 - tol) return true;
            return d2o <= d2 + tol && m_.patch_of[static_cast<std::size_t>(o)] < e;
        };
        if (region <= 3) {
            for (std::int32_t o : m_.at_vertex[static_cast<std::size_t>(v[region - 1])])
                if (other(o)) return true;
            return false;
        }
        return other(m_.nb[static_cast<std::size_t>(tri)][region - 4]);
    }

    TriMesh m_;
    Aabb box_;
    bool side_memory_ = true;
    static constexpr std::uint8_t kSideKnown = 0x10, kSideNeg = 0x20; // in kGeometryMemoryBits
    Real reach_ = 0, arm_ = 0;
    Real scale_ = 1, feature_ = 30;
    Vec3 rot_deg_{0, 0, 0}, shift_{0, 0, 0};
};
} // namespace

GMIX_PLUGIN(
    "mesh", "0.1.0",
    GMIX_GEOMETRY(MeshWall, "mesh",
                  "wall from an STL file, static or rotating: one contact per patch of triangles"))
