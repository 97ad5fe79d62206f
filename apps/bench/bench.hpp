#pragma once
// gmix bench: benchmark scenes run from the command line, printing one table.
#include "cli.hpp"

#include <gmix/core/types.hpp>

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

namespace gmix::bench {
using app::whole_int;
using app::with_exit_codes;
/// gmix bench accuracy [--out DIR] [--quick]: what time step and stiffness cost and buy.
int accuracy(const std::vector<std::string>& args);
/// gmix bench scenes [--scene static_bed,hsbr] [--threads 1,2] [--repeat 3] [--quick] ...:
/// throughput of the peers' scenes, alternating thread counts and variants, medians.
int scenes(const std::vector<std::string>& args);
/// gmix bench machine [--threads 1,2] [--repeat 7] [--quick]: memory bandwidth and peak flops.
int machine(const std::vector<std::string>& args);
} // namespace gmix::bench
