// A plugin built for another plugin ABI version.
#include <gmix/plugin/abi.h>
#include <gmix/plugin/build_id.hpp>
namespace {
const gmix_plugin_desc desc = {999u,   sizeof(gmix_plugin_desc), GMIX_BUILD_ID, "wrongabi", "1", 0,
                               nullptr};
}
extern "C" __attribute__((visibility("default"))) const gmix_plugin_desc* gmix_plugin_entry(void) {
    return &desc;
}
