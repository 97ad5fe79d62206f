// An observer with one key, 'alpha': a config with 'alpah' must be refused by the kernel.
#include <gmix/plugin/plugin.hpp>
namespace {
class Strict final : public gmix::Observer {
public:
    explicit Strict(gmix::Params& p) {
        alpha_ = p.get<gmix::Real>("alpha", 1.0, gmix::ge(0), "a value");
    }
    gmix::Schedule schedule() const override { return {}; }
    void sample(const gmix::SceneView&, const gmix::StepInfo&) override {}
    void finish(gmix::ResultSink&) override {}
    gmix::Real alpha_;
};
} // namespace
GMIX_PLUGIN("strict", "1.0", GMIX_OBSERVER(Strict, "strict", "one key"))
