// A plugin with the right ABI and build id that declares components but gives no list.
#include <gmix/plugin/abi.h>
#include <gmix/plugin/build_id.hpp>
namespace {
const gmix_plugin_desc desc = {
    GMIX_ABI_VERSION, sizeof(gmix_plugin_desc), GMIX_BUILD_ID, "nullcomp", "1", 3, nullptr};
}
extern "C" __attribute__((visibility("default"))) const gmix_plugin_desc* gmix_plugin_entry(void) {
    return &desc;
}
