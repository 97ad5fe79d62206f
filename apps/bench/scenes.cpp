// gmix bench scenes: the benchmark scenes of configs/bench (the peers' static bed and HSBR scene,
// started from the peers' shared states), timed with every thread count and variant measured
// alternately in one invocation, several repetitions each, printed as one table with medians.
#include "bench.hpp"

#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace gmix::bench {
namespace fs = std::filesystem;
namespace {

/// Reset the peak resident set size of this process (Linux: clear_refs 5 resets VmHWM), so that
/// each benchmark run reports its own peak.
void reset_peak_rss() {
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
}
/// Peak resident set size since the last reset (MB); the current RSS if VmHWM is unavailable.
double peak_rss_mb() {
    std::ifstream f("/proc/self/status");
    for (std::string line; std::getline(f, line);)
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) * 1024.0 / 1e6;
    std::ifstream g("/proc/self/statm");
    long pages = 0, rss = 0;
    g >> pages >> rss;
    return static_cast<double>(rss) * 4096.0 / 1e6;
}

double median(std::vector<double> v) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// A small bed for --quick (CI smoke): one layer of 2 mm spheres along the lower half of the shell
/// (outside the blade tips), written in the peers' data layout so the file reader is exercised.
void write_quick_bed(const fs::path& f) {
    std::vector<std::array<Real, 3>> x;
    const Real r = 0.0655, a = 0.0021;
    const int na = static_cast<int>(std::numbers::pi * r / a);
    for (Real z = 0.002; z < 0.148; z += a)
        for (int k = 0; k < na; ++k) {
            const Real t = std::numbers::pi * (1 + (k + 0.5) / na);
            x.push_back({r * std::cos(t), r * std::sin(t), z});
        }
    std::ofstream o(f);
    o << "quick bed for gmix bench --quick\n\n" << x.size() << " atoms\n1 atom types\n\nAtoms\n\n";
    for (std::size_t k = 0; k < x.size(); ++k)
        o << fmt::format("{} 1 0.002 640 {} {} {} 0 0 0\n", k + 1, x[k][0], x[k][1], x[k][2]);
}

struct Measure {
    double pss = 0, wall = 0, rss = 0;
    RunSummary s;
    std::size_t n = 0, contacts = 0;
    double bytes_particle = 0, bytes_contact = 0;
};

Measure run_once(const std::string& config, const std::vector<std::string>& sets, int threads,
                 std::int64_t warm, std::int64_t steps) {
#ifdef _OPENMP
    omp_set_num_threads(threads);
#else
    (void)threads;
#endif
    reset_peak_rss();
    PluginRegistry reg;
    reg.scan(PluginRegistry::default_dirs());
    Params root = Params::from_file(config);
    for (const auto& s : sets) root.set_override(s);
    BuildOptions opt;
    opt.threads = threads;
    opt.out_dir = (fs::temp_directory_path() / "gmix-bench-run").string(); // writers need one
    auto scene = Scene::build(root, reg, opt);
    scene->advance(warm);
    Measure m;
    m.s = scene->advance_timed(steps);
    m.pss = m.s.particle_steps_per_second;
    m.wall = m.s.wall_seconds;
    m.rss = peak_rss_mb();
    m.n = scene->particles().size();
    m.contacts = scene->pp_contacts().size() + scene->pw_contacts().size();
    std::size_t bp = 0;
    for (const auto& [name, b] : scene->particles().column_bytes()) bp += b;
    m.bytes_particle = static_cast<double>(bp);
    m.bytes_contact = static_cast<double>(scene->pp_contacts().bytes_per_contact());
    return m;
}

struct ScenesArgs {
    std::vector<std::string> names{"static_bed", "hsbr"}, sets;
    std::vector<int> threads{1, 2};
    std::vector<std::pair<std::string, std::vector<std::string>>> variants{{"base", {}}};
    int repeat = 3;
    std::int64_t warm = 200, steps = 2000;
    bool quick = false;
    std::string data, out;
    std::vector<std::string> peers;
};

ScenesArgs parse_scenes_args(const std::vector<std::string>& args) {
    ScenesArgs A;
    for (std::size_t k = 0; k < args.size(); ++k) {
        auto val = [&]() -> std::string {
            if (k + 1 >= args.size())
                throw ConfigError(fmt::format("gmix bench scenes: {} needs a value", args[k]));
            return args[++k];
        };
        const std::string& a = args[k];
        auto list = [](const std::string& s) {
            std::vector<std::string> v;
            std::size_t p = 0;
            while (p <= s.size()) {
                const auto q = s.find(',', p);
                v.push_back(s.substr(p, q == std::string::npos ? std::string::npos : q - p));
                if (q == std::string::npos) break;
                p = q + 1;
            }
            return v;
        };
        if (a == "--scene")
            A.names = list(val());
        else if (a == "--threads") {
            A.threads.clear();
            const int hw = std::max(1, omp_get_num_procs());
            for (const auto& t : list(val()))
                A.threads.push_back(static_cast<int>(whole_int("--threads", t, 1, 4 * hw)));
        } else if (a == "--repeat")
            A.repeat = static_cast<int>(whole_int("--repeat", val(), 1, 1000));
        else if (a == "--warm")
            A.warm = whole_int("--warm", val(), 0, std::int64_t{1} << 40);
        else if (a == "--steps")
            A.steps = whole_int("--steps", val(), 1, std::int64_t{1} << 40);
        else if (a == "--data")
            A.data = val();
        else if (a == "--set")
            A.sets.push_back(val());
        else if (a == "--variant") {
            // NAME:key=value;key=value  (measured alternately with the base)
            const std::string v = val();
            const auto c = v.find(':');
            if (c == std::string::npos)
                throw ConfigError("gmix bench scenes: --variant expects NAME:key=value;key=value");
            std::vector<std::string> kv;
            std::size_t p = c + 1;
            while (p < v.size()) {
                const auto q = v.find(';', p);
                kv.push_back(v.substr(p, q == std::string::npos ? std::string::npos : q - p));
                if (q == std::string::npos) break;
                p = q + 1;
            }
            A.variants.push_back({v.substr(0, c), kv});
        } else if (a == "--peers")
            A.peers = list(val());
        else if (a == "--quick")
            A.quick = true;
        else if (a == "--out")
            A.out = val();
        else
            throw ConfigError(fmt::format(
                "gmix bench scenes: unknown option '{}' (--scene, --threads, --repeat, --warm, "
                "--steps, --data, --set, --variant, --peers, --quick, --out)",
                a));
    }
    return A;
}

/// The folder of the start states: the quick bed, or the peers' states unpacked there once.
fs::path prepare_start_states(ScenesArgs& A) {
    const fs::path cache =
        A.out.empty() ? fs::temp_directory_path() / "gmix-bench" : fs::path(A.out);
    fs::create_directories(cache);
    if (A.quick) {
        A.repeat = 1;
        A.warm = 10;
        A.steps = 40;
        write_quick_bed(cache / "quick_bed.data");
    } else {
        if (A.data.empty()) {
            if (const char* e = std::getenv("GMIX_PEERS_DIR")) A.data = e;
        }
        if (A.data.empty())
            throw ConfigError("gmix bench scenes: give the peers' folder with --data DIR (or set "
                              "GMIX_PEERS_DIR), or use --quick");
        if (!fs::exists(fs::path(A.data) / "common" / "bed_static.data.gz"))
            throw ConfigError(fmt::format(
                "gmix bench scenes: no peer start states in '{}' (common/bed_static.data.gz, "
                "data/spun_hsbr.data.gz); give --data DIR or set GMIX_PEERS_DIR, or use --quick",
                A.data));
        const std::pair<const char*, const char*> files[] = {
            {"common/bed_static.data.gz", "bed_static.data"},
            {"data/spun_hsbr.data.gz", "spun_hsbr.data"}};
        for (auto [gz, plain] : files)
            if (!fs::exists(cache / plain)) {
                const std::string cmd =
                    fmt::format("gzip -dc '{}' > '{}.part' && mv '{}.part' '{}'",
                                (fs::path(A.data) / gz).string(), (cache / plain).string(),
                                (cache / plain).string(), (cache / plain).string());
                if (std::system(cmd.c_str()) != 0)
                    throw RuntimeError(fmt::format("gmix bench scenes: cannot unpack '{}'", gz));
            }
    }
    return cache;
}

/// The peer on the same scene and start state (right after ours).
Measure run_peer(const ScenesArgs& A, const fs::path& share, const fs::path& cache,
                 const std::string& code, const std::string& name, int t, std::size_t n) {
    const std::string cmd = fmt::format(
        "NWARM={} NMEAS={} GMIX_PEERS_DIR='{}' bash '{}' {} {} {} '{}'", A.warm, A.steps, A.data,
        (share / "peers" / "run_peer.sh").string(), code, name, t, cache.string());
    FILE* f = popen(cmd.c_str(), "r");
    if (!f) throw RuntimeError("gmix bench scenes: cannot start " + cmd);
    char buf[512];
    std::string line;
    while (std::fgets(buf, sizeof buf, f)) line += buf;
    const int rc = pclose(f);
    char c[64], sc[64];
    int np = 0;
    double pss = 0, loop = 0;
    if (rc != 0 ||
        std::sscanf(line.c_str(), "PEER %63s %63s %d %lf %lf", c, sc, &np, &pss, &loop) != 5)
        throw RuntimeError(
            fmt::format("gmix bench scenes: peer {} failed on {} ({})", code, name, line));
    Measure pm;
    pm.pss = pss;
    pm.wall = loop;
    pm.n = n;
    return pm;
}

struct Key {
    std::string scene, variant;
    int threads;
    bool operator<(const Key& o) const {
        return std::tie(scene, variant, threads) < std::tie(o.scene, o.variant, o.threads);
    }
};
using Results = std::map<Key, std::vector<Measure>>;

Results measure_all(const ScenesArgs& A, const fs::path& share, const fs::path& cache) {
    Results res;
    fmt::print("gmix bench scenes: {} repetitions x {} timed steps after {} warm-up steps; "
               "thread counts and variants alternate within each repetition\n",
               A.repeat, A.steps, A.warm);
    for (int r = 0; r < A.repeat; ++r)
        for (const auto& name : A.names) {
            if (name != "static_bed" && name != "hsbr")
                throw ConfigError(fmt::format(
                    "gmix bench scenes: unknown scene '{}'; available: static_bed, hsbr", name));
            const std::string cfg = (share / "configs" / (name + ".yaml")).string();
            std::vector<std::string> base = A.sets;
            base.push_back(
                fmt::format("particles.0.file={}", (cache / (A.quick          ? "quick_bed.data"
                                                             : name == "hsbr" ? "spun_hsbr.data"
                                                                              : "bed_static.data"))
                                                       .string()));
            for (const auto& [vn, vs] : A.variants)
                for (int t : A.threads) {
                    std::vector<std::string> all = base;
                    all.insert(all.end(), vs.begin(), vs.end());
                    const Measure m = run_once(cfg, all, t, A.warm, A.steps);
                    fmt::print("  run {}/{} {:<10} {:<12} {} thread(s): {:.3e} particle-steps/s "
                               "({:.2f} s)\n",
                               r + 1, A.repeat, name, vn, t, m.pss, m.wall);
                    std::fflush(stdout);
                    res[{name, vn, t}].push_back(m);
                    if (&vn != &A.variants.front().first) continue;
                    for (const auto& code : A.peers) {
                        const Measure pm = run_peer(A, share, cache, code, name, t, m.n);
                        res[{name, "peer:" + code, t}].push_back(pm);
                        fmt::print(
                            "  run {}/{} {:<10} {:<12} {} rank(s):   {:.3e} particle-steps/s "
                            "({:.2f} s)\n",
                            r + 1, A.repeat, name, code, t, pm.pss, pm.wall);
                        std::fflush(stdout);
                    }
                }
        }
    return res;
}

void print_table(const ScenesArgs& A, Results& res) {
    fmt::print(
        "\n| scene | variant | threads | particles | steps | wall s | particle-steps/s "
        "median [min-max] | ns/particle-step | ratio | neighbor % | kinematics % | "
        "slots % | assemble % | other % | rebuilds | peak RSS MB | B/particle | B/contact |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& name : A.names)
        for (const auto& [vn, vs] : A.variants)
            for (int t : A.threads) {
                const auto& ms = res[{name, vn, t}];
                std::vector<double> p, w;
                for (const auto& m : ms) {
                    p.push_back(m.pss);
                    w.push_back(m.wall);
                }
                const double pm = median(p);
                const double base = median([&] {
                    std::vector<double> b;
                    for (const auto& m : res[{name, A.variants.front().first, A.threads.front()}])
                        b.push_back(m.pss);
                    return b;
                }());
                // phase shares of the median run
                const Measure& mm = *std::min_element(ms.begin(), ms.end(), [&](auto& a, auto& b) {
                    return std::fabs(a.pss - pm) < std::fabs(b.pss - pm);
                });
                const auto& ph = mm.s.phase_seconds;
                double tot = 0;
                for (double x : ph) tot += x;
                auto pc = [&](Phase q) {
                    return tot > 0 ? 100 * ph[static_cast<std::size_t>(q)] / tot : 0.0;
                };
                const double known = pc(Phase::neighbor) + pc(Phase::contact_kinematics) +
                                     pc(Phase::contact_slots) + pc(Phase::assemble);
                fmt::print("| {} | {} | {} | {} | {} | {:.2f} | {:.3e} [{:.3e}-{:.3e}] | {:.0f} | "
                           "{:.2f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {:.0f} | {} | {:.0f} | "
                           "{:.0f} | {:.0f} |\n",
                           name, vn, t, mm.n, A.steps, median(w), pm,
                           *std::min_element(p.begin(), p.end()),
                           *std::max_element(p.begin(), p.end()), 1e9 / pm, pm / base,
                           pc(Phase::neighbor), pc(Phase::contact_kinematics),
                           pc(Phase::contact_slots), pc(Phase::assemble), 100 - known,
                           mm.s.rebuilds, mm.rss, mm.bytes_particle, mm.bytes_contact);
            }
    fmt::print("\nratio: median particle-steps/s over that of the first variant on {} thread(s), "
               "same scene, same invocation.\n",
               A.threads.front());
}

void print_peer_table(const ScenesArgs& A, Results& res) {
    if (!A.peers.empty()) {
        fmt::print("\n| scene | threads/ranks | gmix median | peer | peer median [min-max] | "
                   "gmix / peer |\n|---|---|---|---|---|---|\n");
        for (const auto& name : A.names)
            for (int t : A.threads)
                for (const auto& code : A.peers) {
                    std::vector<double> g, q;
                    for (const auto& m : res[{name, A.variants.front().first, t}])
                        g.push_back(m.pss);
                    for (const auto& m : res[{name, "peer:" + code, t}]) q.push_back(m.pss);
                    fmt::print("| {} | {} | {:.3e} | {} | {:.3e} [{:.3e}-{:.3e}] | {:.2f} |\n",
                               name, t, median(g), code, median(q),
                               *std::min_element(q.begin(), q.end()),
                               *std::max_element(q.begin(), q.end()), median(g) / median(q));
                }
        fmt::print(
            "\nPeers run right after gmix for each scene and thread count, alternating, with "
            "the same start state, dt and step counts (apps/bench/peers/run_peer.sh).\n");
    }
}

} // namespace

int scenes(const std::vector<std::string>& args) {
    ScenesArgs A = parse_scenes_args(args);
    // configs/bench and the A.peers' runner, installed next to bin/ (the build tree links them)
    const fs::path share = fs::canonical("/proc/self/exe").parent_path() / "../share/gmix/bench";
    if (!fs::exists(share / "configs"))
        throw ConfigError(fmt::format("gmix bench scenes: cannot find the benchmark scenes in "
                                      "'{}' (a broken install: reinstall gmix)",
                                      share.string()));
    const fs::path cache = prepare_start_states(A);
    Results res = measure_all(A, share, cache);
    print_table(A, res);
    print_peer_table(A, res);
    return 0;
}

} // namespace gmix::bench
