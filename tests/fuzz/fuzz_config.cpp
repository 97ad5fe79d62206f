// libFuzzer target: a YAML config, through Params and every plugin's key parsing, to a built
// scene in check mode. At start-up every component is also parsed in describe mode.
#include "common.hpp"

#include <gmix/plugin/registry.hpp>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    using namespace gmix;
    for (const auto& c : fuzz::registry().components()) {
        Params p = Params::describe_mode(c.name);
        try {
            fuzz::registry().create(c.kind, c.name, p);
        } catch (const Error&) {
            // describe mode stops early for components that need their context
        }
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        gmix::fuzz::check(gmix::fuzz::write_file("config.yaml", data, size));
    } catch (const gmix::Error&) {
    }
    return 0;
}
