// Template for third-party observers: the mass-weighted mean height of the particles over time.
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

namespace {
using namespace gmix;

class MeanHeight final : public Observer {
public:
    explicit MeanHeight(Params& p) : sched_(parse_schedule(p, 100)) {
        axis_ = p.get<int>("axis", 1, in_range(0, 2), "coordinate axis: 0 x, 1 y (up), 2 z");
    }
    Schedule schedule() const override { return sched_; }
    void sample(const SceneView& s, const StepInfo& info) override {
        const ParticleStore& P = s.particles();
        Real m = 0, mh = 0;
        for (std::size_t a = 0; a < P.size(); ++a) {
            m += P.mass[a];
            mh += P.mass[a] * P.x[a][axis_];
        }
        t_.push_back(info.t);
        h_.push_back(m > 0 ? mh / m : 0);
    }
    void finish(ResultSink& out) override {
        out.write_table("", {"t", "mean_height"}, {t_, h_});
        out.attr("", "units", std::string("t: s, mean_height: m"));
    }
    // Checkpoints: save what sample() accumulated, read it back on --restart. Without these
    // three the kernel refuses checkpoint: for a scene that composes this observer.
    bool checkpointable() const override { return true; }
    void save_state(StateWriter& w) const override {
        w.put("t", t_);
        w.put("mean_height", h_);
    }
    void load_state(const StateReader& r) override {
        t_ = r.reals("t");
        h_ = r.reals("mean_height");
    }

private:
    Schedule sched_;
    int axis_ = 1;
    std::vector<Real> t_, h_;
};
} // namespace

GMIX_PLUGIN("mean_height", "1.0.0",
            GMIX_OBSERVER(MeanHeight, "mean_height", "mass-weighted mean particle height"))
