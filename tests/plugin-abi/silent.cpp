// Contact models that break the contract: 'silent' reports no time scale and no reason;
// 'greedy' fills a slot beyond the ones it registered.
#include <gmix/plugin/plugin.hpp>
namespace {
class Silent final : public gmix::ContactModel {
public:
    static constexpr unsigned kSlots = gmix::slot_normal;
    explicit Silent(gmix::Params&) {}
    unsigned slots() const override { return kSlots; }
    void compute(gmix::ContactBatch&) const override {}
    gmix::TimeScales time_scales(gmix::Real) const override { return {}; }
};
class Greedy final : public gmix::ContactModel {
public:
    static constexpr unsigned kSlots = gmix::slot_normal;
    explicit Greedy(gmix::Params&) {}
    unsigned slots() const override { return kSlots | gmix::slot_tangential; }
    void compute(gmix::ContactBatch&) const override {}
    gmix::TimeScales time_scales(gmix::Real) const override {
        return gmix::TimeScales::none("a test model");
    }
};
} // namespace
GMIX_PLUGIN("silent", "1.0", GMIX_CONTACT(Silent, "silent", "no time scales"),
            GMIX_CONTACT(Greedy, "greedy", "fills an unregistered slot"))
