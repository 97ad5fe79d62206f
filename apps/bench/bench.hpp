#pragma once
// gmix bench: benchmark scenes run from the command line, printing one table.
#include <string>
#include <vector>

namespace gmix::bench {
/// gmix bench accuracy [--out DIR] [--quick]: what time step and stiffness cost and buy.
int accuracy(const std::vector<std::string>& args);
/// gmix bench scenes [--scene static_bed,hsbr] [--threads 1,2] [--repeat 3] [--quick] ...:
/// throughput of the peers' scenes, alternating thread counts and variants, medians.
int scenes(const std::vector<std::string>& args);
} // namespace gmix::bench
