// An observer whose constructor throws.
#include <gmix/plugin/plugin.hpp>
#include <stdexcept>
namespace {
class Thrower final : public gmix::Observer {
public:
    explicit Thrower(gmix::Params&) {
        throw std::runtime_error("boom: cannot open the calibration table");
    }
    gmix::Schedule schedule() const override { return {}; }
    void sample(const gmix::SceneView&, const gmix::StepInfo&) override {}
    void finish(gmix::ResultSink&) override {}
};
} // namespace
GMIX_PLUGIN("thrower", "1.0", GMIX_OBSERVER(Thrower, "thrower", "throws in its constructor"))
