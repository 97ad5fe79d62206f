// hsbr_agitator: the rotating agitator of the HSBR: a shaft (solid cylinder about z) and flat
// blades (boxes with rounded edges in the rotating frame), each one wall element (one contact per
// particle per primitive). A blade contact remembers the side of the blade it started on, so a
// pressed particle is never pushed through. It turns about z by a gmix::Motion (the keys rpm,
// rotation_sign, start_time and spin_up are a shorthand for one): the angle is computed from
// time, never accumulated; the surface velocity is Omega x r. The gaps of the scene (tip to
// shell, blades to end plates, facing blades, shaft to blade root) are checked against the
// particle sizes.
#include "shapes.hpp"

#include <gmix/geometry/moving.hpp>
#include <gmix/plugin/plugin.hpp>

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <optional>

namespace {
using namespace gmix;

constexpr Real kDeg = std::numbers::pi / 180;

class Agitator final : public MovingGeometry {
public:
    struct Blade {
        Real z0, z1, angle, r_in, r_out, thickness, edge;
    };
    struct Gap {
        std::string what;
        Real width;
    };

    explicit Agitator(Params& p) {
        parse_rotation(p);
        parse_geometry(p);
        Layout L = parse_layout(p);
        parse_table(p, L);
        if (p.describing()) return;
        check_blades(p, L);
        tip_ = vessel_r_ - clearance_;
        if (!(tip_ > shaft_r_)) p.fail("tip_clearance leaves no blade between shaft and tip");
        if (blades_.empty()) {
            lay_out(p, L);
        } else {
            tip_ = 0;
            for (const auto& b : blades_) tip_ = std::max(tip_, b.r_out);
        }
        round_edges(p, L.edge);
        find_gaps();
    }

private:
    /// The layout keys (the blade positions when there is no blades: table).
    struct Layout {
        Real thick = 0, pair = 0, offset = 0, theta0 = 0, pitch = 0;
        std::optional<Real> edge, end_gap, gap;
        std::vector<Real> widths;
        int per = 2;
    };
    void parse_rotation(Params& p) {
        const char* shorthand[] = {"rpm", "rotation_sign", "start_time", "spin_up"};
        if (p.has("motion")) {
            for (const char* k : shorthand)
                if (p.has(k))
                    p.fail_key(k, "give the rotation as motion: or by the shorthand keys rpm, "
                                  "rotation_sign, start_time, spin_up; not both");
            parse_motion(p);
            return;
        }
        rpm_ = p.get<Real>("rpm", 40.0, ge(0),
                           "rotation speed (revolutions per minute); shorthand, with "
                           "rotation_sign, start_time and spin_up, for motion: {rpm, "
                           "start_time, spin_up}");
        sign_ = p.get<int>("rotation_sign", 1, Bound{Bound::Kind::range, -1, 1},
                           "+1: counter-clockwise seen from +z");
        const Real start =
            p.get<Real>("start_time", 0.0, ge(0),
                        "rotation starts at this time (s); before it the agitator rests");
        const Real spin_up =
            p.get<Real>("spin_up", 0.0, ge(0),
                        "the speed ramps linearly from 0 to rpm over this time (s) after "
                        "start_time");
        if (p.describing()) parse_motion(p);
        if (!p.describing() && sign_ == 0)
            p.fail_key("rotation_sign", "expected +1 or -1 (0 would never turn)");
        set_motion(Motion::rotating(
            Rotation::ramp(Vec3(0, 0, 1), Vec3::Zero(), sign_ * rpm_, start, spin_up)));
        omega_ = rpm_to_rad_per_s(sign_ * rpm_);
    }
    /// The rotation as a gmix::Motion about the z axis (a schedule, a ramp, a constant speed).
    void parse_motion(Params& p) {
        Params mp = p.child("motion", "instead of the shorthand keys: rotation about the z axis "
                                      "(rpm with start_time and spin_up, or rpm_schedule {t, "
                                      "rpm}; axis [0, 0, 1], point [0, 0, z])");
        const Motion m = Motion::parse(mp);
        if (p.describing()) return;
        const Vec3& a = m.rotation().axis();
        if (std::hypot(a.x(), a.y()) > 1e-12 || a.z() < 0)
            mp.fail_key("axis", "the agitator turns about +z: give axis [0, 0, 1] (a negative "
                                "rpm turns it clockwise)");
        if (std::hypot(m.rotation().point().x(), m.rotation().point().y()) > 0)
            mp.fail_key("point", "the shaft lies on x = y = 0: give a point [0, 0, z]");
        if (m.translation().active())
            mp.fail("the agitator does not translate: give a rotation only");
        set_motion(m);
        omega_ = m.rotation().max_speed();
        rpm_ = omega_ * 60 / (2 * std::numbers::pi);
    }
    void parse_geometry(Params& p) {
        length_ = p.get<Real>("length", 0.15, gt(0), "shaft length, from z = 0 (m)");
        shaft_r_ = 0.5 * p.get<Real>("shaft_diameter", 0.02, gt(0), "shaft diameter (m)");
        vessel_r_ =
            p.get<Real>("vessel_radius", 0.067, gt(0), "vessel inner radius (m), for the tip");
        clearance_ =
            p.get<Real>("tip_clearance", 0.014, gt(0),
                        "gap between blade tip and vessel (m); the default is at least twice "
                        "the largest particle diameter of the scale-3 and scale-5 beds");
    }
    Layout parse_layout(Params& p) {
        Layout L;
        L.thick = p.get<Real>("blade_thickness", 0.003, gt(0), "blade thickness (m)");
        L.edge = p.maybe<Real>(
            "blade_edge_radius", ge(0),
            "radius of the blades' rounded edges and tips (m); default: blade_thickness / 2 "
            "(fully rounded tip and edges); 0: sharp box");
        shaft_edge_ = p.get<Real>("shaft_edge_radius", 0.0, ge(0),
                                  "radius of the shaft's rounded rims (m); the shaft runs the "
                                  "full length, so its rims sit against the end plates");
        side_memory_ = p.get<bool>("side_memory", true, any(),
                                   "a blade contact keeps the side it started on (no tunnelling "
                                   "through the blade)");
        gap_check_ = p.choice("gap_check", "warn", {"warn", "error", "off"},
                              "a gap of the scene inside [d_min, 2 d_max) of the run's particles "
                              "(a pinch band): warning, error, or not checked");
        L.end_gap = p.maybe<Real>(
            "end_gap", ge(0),
            "axial gap between the end plates and the outer blades (m); default 0.8 mm (below "
            "the smallest particle of the scaled beds) unless blade_gap_axial is given, which "
            "then sets every gap");
        L.widths =
            p.get<std::vector<Real>>("blade_widths", {0.015, 0.02, 0.02, 0.02, 0.02, 0.02, 0.015},
                                     gt(0), "axial width of each blade position (m)");
        L.gap = p.maybe<Real>("blade_gap_axial", ge(0),
                              "axial gap plate-blade and blade-blade (m); default: equal gaps");
        L.per = p.get<int>("blades_per_position", 2, gt(0), "blades at each position");
        L.pair = p.get<Real>("blade_pair_spacing_deg", 90.0, any(),
                             "angle between the blades of one position (deg)");
        L.offset = p.get<Real>("blade_position_offset_deg", 180.0, any(),
                               "angle step from one position to the next (deg)");
        L.theta0 = p.get<Real>("theta0_deg", 0.0, any(), "angle of the first blade at t = 0 (deg)");
        L.pitch = p.get<Real>("blade_pitch_deg", 0.0, any(), "blade pitch (only 0 is supported)");
        return L;
    }
    void parse_table(Params& p, const Layout& L) {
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
            bl.r_out = b.get<Real>("r_out", vessel_r_ - clearance_, gt(0), "tip radius (m)");
            bl.thickness = b.get<Real>("thickness", L.thick, gt(0), "thickness (m)");
            const auto e = b.maybe<Real>("edge_radius", ge(0),
                                         "rounded edges (m); default: blade_edge_radius");
            bl.edge = e ? *e : -1;
            blades_.push_back(bl);
        }
    }
    void check_blades(Params& p, const Layout& L) {
        if (L.widths.empty() && blades_.empty())
            p.fail_key("blade_widths", "needs at least one blade position (or a blades: table)");
        for (std::size_t k = 0; k < blades_.size(); ++k) {
            const Blade& b = blades_[k];
            if (!(b.r_out > b.r_in))
                p.fail(fmt::format("blades[{}]: r_in = {} m is not below r_out = {} m", k, b.r_in,
                                   b.r_out));
            if (b.r_out > vessel_r_)
                p.fail(fmt::format("blades[{}]: r_out = {} m reaches beyond the vessel radius {} "
                                   "m; keep r_out below vessel_radius",
                                   k, b.r_out, vessel_r_));
            if (b.z0 < 0 || b.z1 > length_)
                p.fail(fmt::format("blades[{}]: z = [{}, {}] m leaves the shaft length [0, {}] m",
                                   k, b.z0, b.z1, length_));
        }
        for (std::size_t k = 0; k < blades_.size(); ++k)
            for (std::size_t j = k + 1; j < blades_.size(); ++j) {
                const Blade &a = blades_[k], &c = blades_[j];
                const bool axial = a.z0 < c.z1 && c.z0 < a.z1;
                const Real da = std::remainder(a.angle - c.angle, 2 * std::numbers::pi);
                const Real rmin = std::max(std::max(a.r_in, c.r_in), 1e-3);
                if (axial && std::fabs(da) * rmin < 0.5 * (a.thickness + c.thickness))
                    p.fail(fmt::format("blades[{}] and blades[{}] overlap (same axial range and "
                                       "angle); move one of them",
                                       k, j));
            }
        if (L.pitch != 0)
            p.fail_key("blade_pitch_deg", "only flat, zero-pitch blades are implemented; set 0");
    }
    /// Blade positions along the shaft from the widths and gaps, blades_per_position each.
    void lay_out(Params& p, const Layout& L) {
        Real wsum = 0;
        for (Real w : L.widths) wsum += w;
        const Real nw = static_cast<Real>(L.widths.size());
        Real ge_ = 0, gi = 0; // end and inner gaps
        const auto end = L.end_gap ? L.end_gap
                         : L.gap   ? std::optional<Real>{}
                                   : std::optional<Real>{8e-4};
        if (end && L.gap) {
            ge_ = *end;
            gi = *L.gap;
        } else if (end) {
            ge_ = *end;
            gi = L.widths.size() > 1 ? (length_ - wsum - 2 * ge_) / (nw - 1) : 0;
        } else {
            gi = ge_ = L.gap ? *L.gap : (length_ - wsum) / (nw + 1);
        }
        if (ge_ < 0 || gi < 0 || wsum + 2 * ge_ + gi * (nw - 1) > length_ * (1 + 1e-12))
            p.fail(fmt::format("the blades ({} m) and gaps do not fit the length {} m", wsum,
                               length_));
        Real z = ge_;
        for (std::size_t k = 0; k < L.widths.size(); ++k) {
            for (int j = 0; j < L.per; ++j)
                blades_.push_back({z, z + L.widths[k],
                                   kDeg * (L.theta0 + L.offset * static_cast<Real>(k) + L.pair * j),
                                   shaft_r_, tip_, L.thick, -1});
            z += L.widths[k] + gi;
        }
    }
    void round_edges(Params& p, const std::optional<Real>& edge) {
        for (auto& b : blades_) {
            if (b.edge < 0) b.edge = edge ? *edge : 0.5 * b.thickness;
            const Real lim =
                0.5 * std::min({b.thickness, b.z1 - b.z0, b.r_out - b.r_in}) * (1 + 1e-12);
            if (b.edge > lim)
                p.fail_key(edge ? "blade_edge_radius" : "blade_thickness",
                           fmt::format("an edge radius of {} m does not fit a blade of thickness "
                                       "{} m, width {} m and length {} m (at most half the "
                                       "smallest)",
                                       b.edge, b.thickness, b.z1 - b.z0, b.r_out - b.r_in));
            b.edge = std::min(b.edge, 0.5 * std::min({b.thickness, b.z1 - b.z0, b.r_out - b.r_in}));
        }
        if (shaft_edge_ > std::min(shaft_r_, 0.5 * length_))
            p.fail_key("shaft_edge_radius", "at most the shaft radius and half its length");
    }
    /// The gaps of the scene, from the actual blades (the gap report and check).
    void find_gaps() {
        auto add_gap = [&](const std::string& what, Real w) {
            for (const auto& g : gaps_)
                if (std::fabs(g.width - w) < 1e-9) return;
            gaps_.push_back({what, w});
        };
        Real zmin = kInf, zmax = -kInf;
        for (std::size_t k = 0; k < blades_.size(); ++k) {
            const Blade& b = blades_[k];
            add_gap(fmt::format("tip to shell (blade {})", k), vessel_r_ - b.r_out);
            if (b.r_in > shaft_r_)
                add_gap(fmt::format("shaft to blade {} root", k), b.r_in - shaft_r_);
            zmin = std::min(zmin, b.z0);
            zmax = std::max(zmax, b.z1);
            for (std::size_t j = 0; j < blades_.size(); ++j) {
                const Blade& c = blades_[j];
                if (j == k || c.z0 < b.z1) continue;
                Real da = std::remainder(c.angle - b.angle, 2 * std::numbers::pi);
                if (std::fabs(da) * std::max(b.r_in, 1e-3) > 0.5 * (b.thickness + c.thickness))
                    continue;         // they do not face each other
                bool between = false; // another blade at this angle in between
                for (const Blade& e : blades_)
                    if (e.z0 >= b.z1 && e.z1 <= c.z0 && &e != &b && &e != &c &&
                        std::fabs(std::remainder(e.angle - b.angle, 2 * std::numbers::pi)) < 1e-9)
                        between = true;
                if (!between)
                    add_gap(fmt::format("blade {} to blade {} (axial)", k, j), c.z0 - b.z1);
            }
        }
        if (!blades_.empty()) {
            add_gap("end plate z = 0 to the first blade", zmin);
            add_gap("last blade to the end plate z = length", length_ - zmax);
        }
    }

public:
    Aabb bounds(Real) const override { return {Vec3(-tip_, -tip_, 0), Vec3(tip_, tip_, length_)}; }
    int elements() const override { return 1 + static_cast<int>(blades_.size()); }
    std::string element_name(int e) const override {
        return e == 0 ? "shaft" : fmt::format("blade {}", e - 1);
    }
    Real motion_arm() const override { return tip_; }

    bool element_bounds(int e, Aabb& box) const override {
        if (e == 0) {
            box = {Vec3(-shaft_r_, -shaft_r_, 0), Vec3(shaft_r_, shaft_r_, length_)};
            return true;
        }
        const Blade& b = blades_[static_cast<std::size_t>(e - 1)];
        const Real a = b.angle + pose().angle, c = std::cos(a), sn = std::sin(a);
        box = Aabb{};
        for (Real u : {b.r_in, b.r_out})
            for (Real v : {-0.5 * b.thickness, 0.5 * b.thickness})
                for (Real z : {b.z0, b.z1}) box.expand(Vec3(c * u - sn * v, sn * u + c * v, z));
        return true;
    }
    bool surface_mesh(Mesh& m) const override {
        m.clear();
        m.add_cylinder(shaft_r_, 0, length_, 16, true); // symmetric: it need not turn
        const Real phi = pose().angle;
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
        const Real phi = pose().angle;
        const Real w = pose().omega.z();
        for (std::size_t k = 0; k < s.n; ++k) {
            const Vec3& x = s.x[k];
            Real d = 0;
            Vec3 n = Vec3::Zero();
            const int e = s.element[k];
            if (e == 0) {
                d = shaft_edge_ > 0
                        ? shapes::rounded_cylinder_distance(x, shaft_r_, 0, length_, shaft_edge_, n)
                        : shapes::cylinder_distance(x, shaft_r_, 0, length_, n);
            } else {
                const Blade& b = blades_[static_cast<std::size_t>(e - 1)];
                const Real a = b.angle + phi, c = std::cos(a), sn = std::sin(a);
                // local frame: u radial, v tangential (the thin axis), z axial
                const Vec3 loc(c * x.x() + sn * x.y(), -sn * x.x() + c * x.y(), x.z());
                Vec3 nl = Vec3::Zero();
                std::uint8_t* mem = side_memory_ && s.memory ? s.memory + k : nullptr;
                const int side = mem && (*mem & kSideKnown) ? ((*mem & kSideNeg) ? -1 : 1) : 0;
                d = shapes::rounded_box_distance(loc, Vec3(b.r_in, -0.5 * b.thickness, b.z0),
                                                 Vec3(b.r_out, 0.5 * b.thickness, b.z1), b.edge, nl,
                                                 1, side);
                if (mem) remember_side(*mem, side, loc, b, s.radius[k] - d > 0);
                n = Vec3(c * nl.x() - sn * nl.y(), sn * nl.x() + c * nl.y(), nl.z());
            }
            h.distance[k] = d;
            h.normal[k] = n;
            const Vec3 cp = x - 0.5 * (s.radius[k] + d) * n; // the contact point
            h.velocity[k] = Vec3(-w * cp.y(), w * cp.x(), 0);
        }
    }

    std::string report() const override {
        const Real g = vessel_r_ - tip_;
        std::string r = fmt::format(
            "  hsbr_agitator: {} rpm (Omega = {:.4g} rad/s, period {:.4g} s), shaft radius {} m, "
            "{} blades, tip radius {:.4g} m, tip speed {:.4g} m/s, Fr = Omega^2 R_v/g = {:.4g}, "
            "Fr_paper = Omega^2 D_v/g = {:.4g}",
            rpm_, omega_, rpm_ > 0 ? 60 / rpm_ : kInf, shaft_r_, blades_.size(), tip_,
            std::fabs(omega_) * tip_, omega_ * omega_ * (tip_ + g) / 9.81,
            2 * omega_ * omega_ * (tip_ + g) / 9.81);
        r += fmt::format("\n  hsbr_agitator: blade edge radius {}, side memory {}, shaft rim "
                         "radius {} m",
                         edge_summary(), side_memory_ ? "on" : "off", shaft_edge_);
        r += "\n  hsbr_agitator: gaps against the particles (pinch band: d_min <= gap < 2 d_max; "
             "a gap g pinches radii in [g/4, g/2)):";
        for (const auto& g : gaps_) r += "\n    " + gap_line(g);
        return r;
    }
    void bind(const BindContext& ctx) override {
        for (Real x : *ctx.planned_radius) {
            rmin_ = std::min(rmin_, x);
            rmax_ = std::max(rmax_, x);
        }
        if (gap_check_ == "off" || !std::isfinite(rmin_)) return;
        for (const auto& g : gaps_)
            if (in_band(g.width)) {
                const std::string msg = fmt::format(
                    "hsbr_agitator: the gap '{}' of {:.4g} m lies in the pinch band [d_min, 2 "
                    "d_max) = [{:.4g}, {:.4g}) m of this run's particles: two particles can lock "
                    "in it; widen it to >= {:.4g} m or narrow it below {:.4g} m (gap_check: off "
                    "to accept)",
                    g.what, g.width, 2 * rmin_, 4 * rmax_, 4 * rmax_, 2 * rmin_);
                if (gap_check_ == "error") throw ConfigError(msg);
                std::fprintf(stderr,
                             "gmix: warning: %s; this stops nothing: how deep the run goes is "
                             "in its overlap record (deep-contact fractions per phase)\n",
                             msg.c_str());
            }
    }
    bool in_band(Real g) const { return g >= 2 * rmin_ && g < 4 * rmax_; }
    std::string gap_line(const Gap& g) const {
        std::string l = fmt::format("{}: {:.4g} m", g.what, g.width);
        if (!std::isfinite(rmin_)) return l;
        if (!in_band(g.width))
            return l + (g.width < 2 * rmin_ ? " (below d_min: no particle enters)"
                                            : " (>= 2 d_max: two particles pass)");
        const Real lo = std::max(rmin_, 0.25 * g.width), hi = std::min(rmax_, 0.5 * g.width);
        return l + fmt::format(" -- PINCH BAND: radii {:.4g}-{:.4g} m of this run can lock in it",
                               lo, hi);
    }
    std::string edge_summary() const {
        Real lo = kInf, hi = 0;
        for (const auto& b : blades_) {
            lo = std::min(lo, b.edge);
            hi = std::max(hi, b.edge);
        }
        if (blades_.empty()) return "-";
        return lo == hi ? fmt::format("{} m", lo) : fmt::format("{}-{} m", lo, hi);
    }

private:
    Real rpm_ = 40, omega_ = 0, length_ = 0.15, shaft_r_ = 0.01, clearance_ = 0.007, tip_ = 0.06;
    int sign_ = 1;
    Real rmin_ = kInf, rmax_ = 0, shaft_edge_ = 0, vessel_r_ = 0.067;
    bool side_memory_ = true;
    /// Side memory of a blade contact: set at the first touch from the centre's side of the
    /// blade's mid-plane, then moved with a centre that goes around an edge or the tip.
    static void remember_side(std::uint8_t& mem, int side, const Vec3& loc, const Blade& b,
                              bool touching) {
        int now = shapes::box_side_after(loc, Vec3(b.r_in, -0.5 * b.thickness, b.z0),
                                         Vec3(b.r_out, 0.5 * b.thickness, b.z1), b.edge, 1, side);
        if (now == 0 && touching) now = loc.y() < 0 ? -1 : 1;
        if (now == side || (side == 0 && !touching)) return;
        mem = static_cast<std::uint8_t>((mem & ~(kSideKnown | kSideNeg)) | kSideKnown |
                                        (now < 0 ? kSideNeg : 0));
    }
    std::string gap_check_ = "warn";
    std::vector<Blade> blades_;
    std::vector<Gap> gaps_;
    static constexpr std::uint8_t kSideKnown = 0x10, kSideNeg = 0x20;
};
} // namespace

GMIX_PLUGIN("hsbr_agitator", "0.1.0",
            GMIX_GEOMETRY(Agitator, "hsbr_agitator",
                          "rotating HSBR agitator: shaft and flat blades with rounded edges (exact "
                          "distances, side memory, gap check)"))
