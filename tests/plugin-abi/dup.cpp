// Two files built from this source both provide observer 'dup_obs'.
#include <gmix/plugin/plugin.hpp>
namespace {
class Dup final : public gmix::Observer {
public:
    explicit Dup(gmix::Params&) {}
    gmix::Schedule schedule() const override { return {}; }
    void sample(const gmix::SceneView&, const gmix::StepInfo&) override {}
    void finish(gmix::ResultSink&) override {}
};
} // namespace
GMIX_PLUGIN("dup_" DUP_VERSION, "1.0", GMIX_OBSERVER(Dup, "dup_obs", "duplicate"))
