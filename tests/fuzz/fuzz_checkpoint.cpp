// libFuzzer target: a damaged copy of a real checkpoint, restored into the scene that wrote it.
#include "h5mutate.hpp"
#include "seed_run.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace gmix;
    const std::string& seed = fuzz::seed_run();
    const std::string ck = fuzz::copy_of(seed + "/checkpoint.h5", "checkpoint.h5");
    fuzz::h5_mutate(ck, data, size);
    try {
        BuildOptions opt;
        opt.out_dir = fuzz::scratch() + "/restart";
        auto scene = Scene::build(fuzz::seed_config(), fuzz::registry(), opt);
        scene->load_checkpoint(ck, false);
        scene->advance(2); // a restored state must be usable
    } catch (const Error&) {
    }
    return 0;
}
