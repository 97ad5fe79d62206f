// gmix-bench: the benchmarks, a program of their own (gmix bench ... runs it). Speed and memory
// are measured here, never by timed tests.
#include "bench.hpp"

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    using namespace gmix;
    const std::string which = argc >= 2 ? argv[1] : "";
    const std::vector<std::string> args(argv + (argc >= 2 ? 2 : 1), argv + argc);
    return bench::with_exit_codes([&]() -> int {
        if (which == "accuracy") return bench::accuracy(args);
        if (which == "scenes") return bench::scenes(args);
        if (which == "machine") return bench::machine(args);
        throw ConfigError(
            fmt::format("gmix bench: {} benchmark '{}'; available: accuracy, scenes, machine",
                        which.empty() ? "no" : "unknown", which));
    });
}
