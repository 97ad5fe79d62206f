// Template for third-party observers: the mass-weighted mean height of the particles over time.
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

namespace {
using namespace gmix;

class MeanHeight final : public CheckpointFields<MeanHeight> {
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
    // Checkpoints: what sample() accumulated, as one field list that CheckpointFields saves
    // and reads back on --restart (gmix/io/state_fields.hpp). An observer without checkpoint
    // state makes the kernel refuse checkpoint: for a scene that composes it.
    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("t", s.t_);
        io("mean_height", s.h_);
    }

private:
    Schedule sched_;
    int axis_ = 1;
    std::vector<Real> t_, h_;
};
} // namespace

GMIX_PLUGIN("mean_height", "1.0.0",
            GMIX_OBSERVER(MeanHeight, "mean_height", "mass-weighted mean particle height"))
