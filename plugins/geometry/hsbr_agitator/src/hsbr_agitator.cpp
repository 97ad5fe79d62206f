// hsbr_agitator: the rotating agitator of the HSBR (shared/spec/hsbr.md section 2): a shaft
// (solid cylinder about z) and flat rectangular blades (boxes in the rotating frame), each one
// wall element (one contact per particle per primitive). The angle is computed from time,
// theta(t) = theta_k + sign Omega t, never accumulated; the surface velocity is Omega x r.
#include "shapes.hpp"

#include <gmix/plugin/plugin.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace {
using namespace gmix;

constexpr Real kDeg = std::numbers::pi / 180;

class Agitator final : public Geometry {
public:
    struct Blade {
        Real z0, z1, angle, r_in, r_out, thickness;
    };

    explicit Agitator(Params& p) {
        rpm_ = p.get<Real>("rpm", 40.0, ge(0), "rotation speed (revolutions per minute)");
        sign_ = p.get<int>("rotation_sign", 1, Bound{Bound::Kind::range, -1, 1},
                           "+1: counter-clockwise seen from +z");
        start_ = p.get<Real>("start_time", 0.0, ge(0),
                             "rotation starts at this time (s); before it the agitator rests");
        length_ = p.get<Real>("length", 0.15, gt(0), "shaft length, from z = 0 (m)");
        shaft_r_ = 0.5 * p.get<Real>("shaft_diameter", 0.02, gt(0), "shaft diameter (m)");
        const Real vessel_r =
            p.get<Real>("vessel_radius", 0.067, gt(0), "vessel inner radius (m), for the tip");
        clearance_ =
            p.get<Real>("tip_clearance", 0.007, gt(0), "gap between blade tip and vessel (m)");
        const Real thick = p.get<Real>("blade_thickness", 0.003, gt(0), "blade thickness (m)");
        const auto widths =
            p.get<std::vector<Real>>("blade_widths", {0.015, 0.02, 0.02, 0.02, 0.02, 0.02, 0.015},
                                     gt(0), "axial width of each blade position (m)");
        const auto gap =
            p.maybe<Real>("blade_gap_axial", ge(0),
                          "axial gap plate-blade and blade-blade (m); default: equal gaps");
        const int per = p.get<int>("blades_per_position", 2, gt(0), "blades at each position");
        const Real pair = p.get<Real>("blade_pair_spacing_deg", 90.0, any(),
                                      "angle between the blades of one position (deg)");
        const Real offset = p.get<Real>("blade_position_offset_deg", 180.0, any(),
                                        "angle step from one position to the next (deg)");
        const Real theta0 =
            p.get<Real>("theta0_deg", 0.0, any(), "angle of the first blade at t = 0 (deg)");
        const Real pitch =
            p.get<Real>("blade_pitch_deg", 0.0, any(), "blade pitch (only 0 is supported)");
        for (Params b : p.list("blades", "explicit blade table instead of the layout keys")) {
            const auto z = b.get<std::vector<Real>>("z", any(), "[z_start, z_end] (m)");
            if (!b.describing() && (z.size() != 2 || !(z[1] > z[0])))
                b.fail_key("z", "expected [z_start, z_end] with z_end > z_start");
            Blade bl{};
            if (z.size() == 2) {
                bl.z0 = z[0];
                bl.z1 = z[1];
            }
            bl.angle = kDeg * b.get<Real>("angle_deg", any(), "blade angle at t = 0 (deg)");
            bl.r_in = b.get<Real>("r_in", shaft_r_, ge(0), "inner radius (m)");
            bl.r_out = b.get<Real>("r_out", vessel_r - clearance_, gt(0), "tip radius (m)");
            bl.thickness = b.get<Real>("thickness", thick, gt(0), "thickness (m)");
            blades_.push_back(bl);
        }
        if (p.describing()) return;
        if (pitch != 0)
            p.fail_key("blade_pitch_deg", "only flat, zero-pitch blades are implemented; set 0");
        tip_ = vessel_r - clearance_;
        if (!(tip_ > shaft_r_)) p.fail("tip_clearance leaves no blade between shaft and tip");
        if (blades_.empty()) {
            Real wsum = 0;
            for (Real w : widths) wsum += w;
            const Real g = gap ? *gap : (length_ - wsum) / static_cast<Real>(widths.size() + 1);
            if (g < 0 || wsum + g * static_cast<Real>(widths.size() + 1) > length_ * (1 + 1e-12))
                p.fail(fmt::format("the blades ({} m) and gaps do not fit the length {} m", wsum,
                                   length_));
            Real z = g;
            for (std::size_t k = 0; k < widths.size(); ++k) {
                for (int j = 0; j < per; ++j)
                    blades_.push_back({z, z + widths[k],
                                       kDeg * (theta0 + offset * static_cast<Real>(k) + pair * j),
                                       shaft_r_, tip_, thick});
                z += widths[k] + g;
            }
        } else {
            tip_ = 0;
            for (const auto& b : blades_) tip_ = std::max(tip_, b.r_out);
        }
        omega_ = sign_ * rpm_ * 2 * std::numbers::pi / 60;
    }

    Real angle(Real t) const { return omega_ * std::max<Real>(0, t - start_); }
    Aabb bounds(Real) const override { return {Vec3(-tip_, -tip_, 0), Vec3(tip_, tip_, length_)}; }
    int elements() const override { return 1 + static_cast<int>(blades_.size()); }
    std::string element_name(int e) const override {
        return e == 0 ? "shaft" : fmt::format("blade {}", e - 1);
    }
    void advance(Real t, Real dt) override { t_ = t + dt; }
    void save_state(StateWriter& w) const override { w.put_real("t", t_); }
    void load_state(const StateReader& r) override { t_ = r.real("t"); }
    Real max_surface_speed() const override { return std::fabs(omega_) * tip_; }
    Vec3 angular_velocity() const override { return Vec3(0, 0, t_ >= start_ ? omega_ : 0.0); }

    bool element_bounds(int e, Aabb& box) const override {
        if (e == 0) {
            box = {Vec3(-shaft_r_, -shaft_r_, 0), Vec3(shaft_r_, shaft_r_, length_)};
            return true;
        }
        const Blade& b = blades_[static_cast<std::size_t>(e - 1)];
        const Real a = b.angle + angle(t_), c = std::cos(a), sn = std::sin(a);
        box = Aabb{};
        for (Real u : {b.r_in, b.r_out})
            for (Real v : {-0.5 * b.thickness, 0.5 * b.thickness})
                for (Real z : {b.z0, b.z1}) box.expand(Vec3(c * u - sn * v, sn * u + c * v, z));
        return true;
    }
    bool surface_mesh(Mesh& m) const override {
        m.clear();
        m.add_cylinder(shaft_r_, 0, length_, 16, true); // symmetric: it need not turn
        const Real phi = angle(t_);
        for (const Blade& b : blades_) {
            const Real a = b.angle + phi, c = std::cos(a), sn = std::sin(a);
            std::array<Vec3, 8> k;
            for (int q = 0; q < 8; ++q) {
                const Real u = q & 1 ? b.r_out : b.r_in;
                const Real v = (q & 2 ? 0.5 : -0.5) * b.thickness;
                k[static_cast<std::size_t>(q)] =
                    Vec3(c * u - sn * v, sn * u + c * v, q & 4 ? b.z1 : b.z0);
            }
            m.add_box(k);
        }
        return true;
    }
    void query(const SphereBatch& s, SurfaceHits& h) const override {
        const Real phi = angle(t_);
        const Real w = t_ >= start_ ? omega_ : 0.0;
        for (std::size_t k = 0; k < s.n; ++k) {
            const Vec3& x = s.x[k];
            Real d = 0;
            Vec3 n = Vec3::Zero();
            const int e = s.element[k];
            if (e == 0) {
                d = shapes::cylinder_distance(x, shaft_r_, 0, length_, n);
            } else {
                const Blade& b = blades_[static_cast<std::size_t>(e - 1)];
                const Real a = b.angle + phi, c = std::cos(a), sn = std::sin(a);
                // local frame: u radial, v tangential, z axial
                const Vec3 loc(c * x.x() + sn * x.y(), -sn * x.x() + c * x.y(), x.z());
                Vec3 nl = Vec3::Zero();
                d = shapes::box_distance(loc, Vec3(b.r_in, -0.5 * b.thickness, b.z0),
                                         Vec3(b.r_out, 0.5 * b.thickness, b.z1), nl);
                n = Vec3(c * nl.x() - sn * nl.y(), sn * nl.x() + c * nl.y(), nl.z());
            }
            h.distance[k] = d;
            h.normal[k] = n;
            const Vec3 cp = x - 0.5 * (s.radius[k] + d) * n; // the contact point
            h.velocity[k] = Vec3(-w * cp.y(), w * cp.x(), 0);
        }
    }

    std::string report() const override {
        const Real g = clearance_;
        std::string r = fmt::format(
            "  hsbr_agitator: {} rpm (Omega = {:.4g} rad/s, period {:.4g} s), shaft radius {} m, "
            "{} blades, tip radius {:.4g} m, tip speed {:.4g} m/s, Fr = Omega^2 R_v/g = {:.4g}, "
            "Fr_paper = Omega^2 D_v/g = {:.4g}",
            rpm_, omega_, rpm_ > 0 ? 60 / rpm_ : kInf, shaft_r_, blades_.size(), tip_,
            std::fabs(omega_) * tip_, omega_ * omega_ * (tip_ + g) / 9.81,
            2 * omega_ * omega_ * (tip_ + g) / 9.81);
        r += fmt::format("\n  hsbr_agitator: pinch band for the tip clearance {} m: particle radii "
                         "in ({:.4g}, {:.4g}) m",
                         g, 0.5 * g, g);
        if (std::isfinite(rmin_))
            r += (rmax_ <= 0.5 * g || rmin_ >= g)
                     ? fmt::format(" -- none of the radii {:.4g}-{:.4g} m is in it", rmin_, rmax_)
                     : fmt::format(" -- WARNING: radii {:.4g}-{:.4g} m overlap the band", rmin_,
                                   rmax_);
        return r;
    }
    void bind(const BindContext& ctx) override {
        for (Real x : *ctx.planned_radius) {
            rmin_ = std::min(rmin_, x);
            rmax_ = std::max(rmax_, x);
        }
    }

private:
    Real rpm_ = 40, omega_ = 0, start_ = 0, length_ = 0.15, shaft_r_ = 0.01, clearance_ = 0.007,
         tip_ = 0.06;
    int sign_ = 1;
    Real t_ = 0, rmin_ = kInf, rmax_ = 0;
    std::vector<Blade> blades_;
};
} // namespace

GMIX_PLUGIN(
    "hsbr_agitator", "0.1.0",
    GMIX_GEOMETRY(Agitator, "hsbr_agitator",
                  "rotating HSBR agitator: shaft and flat blades (exact sphere-box distance)"))
