// A plugin whose build id differs (as if built by another compiler or gmix version).
#include <gmix/plugin/abi.h>
namespace {
const gmix_plugin_desc desc = {GMIX_ABI_VERSION,
                               sizeof(gmix_plugin_desc),
                               "gcc-7 c++201703 real8 eigen3.3.0 gmix0.0",
                               "wrongbuild",
                               "1",
                               0,
                               nullptr};
}
extern "C" __attribute__((visibility("default"))) const gmix_plugin_desc* gmix_plugin_entry(void) {
    return &desc;
}
