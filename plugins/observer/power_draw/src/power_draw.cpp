// power_draw: shaft torque and power of a moving geometry (the HSBR agitator, a drum) over time,
// from the loads the particles exert on it: motor torque = -(torque of the particles about the
// rotation axis), power = motor torque x Omega - force . (translation velocity).
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <cmath>

namespace {
using namespace gmix;

class PowerDraw final : public CheckpointFields<PowerDraw> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit PowerDraw(Params& p) : sched_(parse_schedule(p, 100)) {
        geometry_ = p.get<std::string>("geometry", "", any(),
                                       "geometry name; default: the first rotating geometry");
        t_from_ = p.get<Real>("average_from", 0.0, ge(0),
                              "time from which the mean torque and power are taken (s)");
        sched_.from = t_from_;
        sched_.from_key = "average_from";
        where_ = p.where();
    }
    Schedule schedule() const override { return sched_; }
    void bind(const BindContext& ctx) override {
        // resolve the geometry before the run, so that a wrong name cannot waste it
        if (!ctx.geometry_names || !ctx.geometries)
            throw ConfigError("power_draw: the host gives no geometry names to bind to");
        const auto& names = *ctx.geometry_names;
        for (std::size_t k = 0; k < names.size() && g_ < 0; ++k)
            if (geometry_.empty() ? (*ctx.geometries)[k]->max_surface_speed() > 0
                                  : names[k] == geometry_)
                g_ = static_cast<int>(k);
        if (g_ < 0)
            throw ConfigError(fmt::format(
                "power_draw at {}: no {} geometry (geometries: {}); set 'geometry' to one of them",
                where_, geometry_.empty() ? "rotating" : "'" + geometry_ + "'",
                names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
        if ((*ctx.geometries)[static_cast<std::size_t>(g_)]->max_surface_speed() <= 0)
            throw ConfigError(fmt::format("power_draw at {}: geometry '{}' does not move, so it "
                                          "draws no power; name a rotating geometry",
                                          where_, names[static_cast<std::size_t>(g_)]));
    }
    void sample(const SceneView& s, const StepInfo& info) override {
        const Geometry& G = *s.geometries()[static_cast<std::size_t>(g_)];
        const Vec3 w = G.angular_velocity(), v = G.translation_velocity();
        const WallLoads L = s.geometry_loads(static_cast<std::size_t>(g_));
        // the loads' torque is about the origin; about the axis: T - c x F
        const Vec3 c = G.rotation_center();
        const Vec3 T = c.isZero() ? L.torque : Vec3(L.torque - c.cross(L.force));
        const Real axis_torque = w.norm() > 0 ? T.dot(w.normalized()) : T.z();
        const Real motor = -axis_torque; // the motor holds the speed against the particles
        Real power = motor * w.norm();
        if (!v.isZero()) power -= L.force.dot(v); // and pushes a translating wall
        t_.push_back(info.t);
        torque_.push_back(motor);
        power_.push_back(power);
        fy_.push_back(L.force.y());
    }
    void finish(ResultSink& out) override {
        out.write_table("", {"t", "shaft_torque", "power", "force_y"}, {t_, torque_, power_, fy_});
        Real st = 0, sp = 0;
        int n = 0;
        for (std::size_t k = 0; k < t_.size(); ++k)
            if (t_[k] >= t_from_) {
                st += torque_[k];
                sp += power_[k];
                ++n;
            }
        out.attr("", "mean_shaft_torque", n ? st / n : NAN);
        out.attr("", "mean_power", n ? sp / n : NAN);
        out.attr("", "average_from", t_from_);
        out.attr(
            "", "units",
            std::string("t: s, shaft_torque: N m (motor), power: W, force_y: N (on the geometry)"));
    }

    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("t", s.t_);
        io("torque", s.torque_);
        io("power", s.power_);
        io("fy", s.fy_);
        io("geometry_index", s.g_);
    }

private:
    Schedule sched_;
    std::string geometry_, where_;
    Real t_from_ = 0;
    int g_ = -1;
    std::vector<Real> t_, torque_, power_, fy_;
};
} // namespace

GMIX_PLUGIN("power_draw", "0.1.0",
            GMIX_OBSERVER(PowerDraw, "power_draw",
                          "shaft torque and power draw of a rotating geometry"))
