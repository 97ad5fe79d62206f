// gmix: the command-line program. Plugins are loaded at run time; gmix links none of them.
#include "../bench/bench.hpp"

#include <gmix/core/version.hpp>
#include <gmix/io/trajectory.hpp>
#include <gmix/plugin/build_id.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#ifdef GMIX_HAVE_OPENMP
#include <omp.h>
#endif

namespace fs = std::filesystem;
using namespace gmix;

namespace {

const char* kUsage = R"(usage: gmix <command> [options]

commands:
  run CONFIG [--set key.path=value]... [--out DIR] [--threads N]
           [--restart CHECKPOINT [--restart-force]] [--stop-at STEP]
                      build the scene from CONFIG (YAML) and run it; results go to DIR
                      (default out/<config name>): results.h5, resolved.yaml. --restart
                      continues a run from its checkpoint (bitwise exact); --stop-at writes a
                      checkpoint after STEP and stops. SIGINT/SIGTERM write one and stop.
  analyze TRAJECTORY.h5 --config ANALYSIS.yaml [--out DIR] [--until T] [--set key.path=value]...
                      run the observers of ANALYSIS.yaml (species:, geometry:, observers:) on
                      the frames of a trajectory written by h5md_writer; results.h5 in DIR
                      (default out/<analysis name>) as a run would write them; --until T
                      uses only the frames at t <= T s (a shorter run from the same frames)
  plot RESULTS.h5 [--trajectory TRAJECTORY.h5] [--out DIR] [--times t1,t2,...]
                      pictures: bed snapshots coloured by the axial and radial labels and a
                      one-page report with every observer's plot (Python + matplotlib)
  check CONFIG [--set key.path=value]... [--write-config FILE]
                      validate everything (plugins, keys, placement, time step), run nothing;
                      --write-config writes CONFIG with the overrides applied (a runnable
                      file; left untouched when it already holds the same text)
  study STUDY.yaml [--cores N] [--slurm PROFILE_DIR] [--dry-run] [--table-only] [-- SNAKEMAKE...]
                      a matrix of cases (fills x speeds x seeds, any key an axis) through
                      Snakemake, locally or on Slurm: case table with cost, resumable runs,
                      one results table, figures (see docs/study.md)
  plugins             list every loaded component: kind, name, version, file, summary
  describe NAME [--markdown]
                      the YAML keys of component NAME: type, default, constraint, meaning
  bench accuracy [--out DIR] [--quick]
  bench scenes [--scene static_bed,hsbr] [--threads 1,2] [--repeat 3] [--steps 2000]
               [--warm 200] [--variant NAME:key=v;key=v]... [--set key=v] [--data DIR]
               [--peers liggghts,lammps] [--quick]
                      time step and stiffness sweep of Hertz impacts: errors and cost
  version             print the version and build id

Plugins are searched in GMIX_PLUGIN_PATH and in lib/gmix/plugins next to the gmix library.
Exit codes: 0 success, 1 I/O error (e.g. disk full), 2 bad input (config, plugin, command line,
checkpoint), 3 the run became unstable, 128+N stopped by signal N (checkpoint written).
)";

/// The part of the usage text about one command (its lines up to the next command).
std::string command_usage(const std::string& cmd) {
    const std::string u = kUsage;
    const std::string head = "\n  " + cmd + " ";
    auto a = u.find(head);
    if (a == std::string::npos) a = u.find("\n  " + cmd + "\n");
    if (a == std::string::npos) return u;
    std::string out = "usage: gmix";
    std::size_t pos = a + 1;
    bool first = true;
    while (pos < u.size()) {
        const auto e = u.find('\n', pos);
        const std::string line = u.substr(pos, e - pos);
        // a new command starts at two spaces and a lower-case letter
        if (!first && line.size() > 2 && line[0] == ' ' && line[1] == ' ' && line[2] != ' ' &&
            line.rfind("  " + cmd + " ", 0) != 0)
            break;
        if (line.empty()) break;
        out += first ? line.substr(1) + "\n" : line + "\n";
        first = false;
        if (e == std::string::npos) break;
        pos = e + 1;
    }
    return out;
}

struct Cli {
    std::string command, config;
    std::vector<std::string> sets;
    std::string out;
    int threads = 0;
    bool markdown = false;
    std::string restart, analysis, write_config;
    double until = INFINITY;
    bool restart_force = false;
    std::int64_t stop_at = -1;
};

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int sig) {
    if (g_stop == 0) g_stop = sig; // later signals are ignored: the checkpoint is finished
}

Cli parse(int argc, char** argv) {
    Cli c;
    if (argc < 2) throw ConfigError("no command given; try 'gmix --help'");
    c.command = argv[1];
    for (int k = 2; k < argc; ++k) {
        std::string a = argv[k];
        if (a == "--help" || a == "-h") {
            std::fputs(command_usage(c.command).c_str(), stdout);
            std::exit(0);
        }
        auto value = [&](const char* opt) {
            if (k + 1 >= argc) throw ConfigError(fmt::format("option {} needs a value", opt));
            return std::string(argv[++k]);
        };
        if (a == "--set")
            c.sets.push_back(value("--set"));
        else if (a.rfind("--set=", 0) == 0)
            c.sets.push_back(a.substr(6));
        else if (a == "--out")
            c.out = value("--out");
        else if (a == "--threads") {
            const std::string v = value("--threads");
            const int hw = std::max(1, omp_get_num_procs());
            std::int64_t t = 0;
            try {
                t = gmix::bench::whole_int("--threads", v, 1, std::int64_t{1} << 30);
            } catch (const ConfigError&) {
                throw ConfigError(fmt::format("--threads expects a positive integer, got '{}'", v));
            }
            if (t > 4 * hw)
                throw ConfigError(fmt::format("--threads {} is more than 4 x the {} processors of "
                                              "this machine; use --threads {} or fewer",
                                              t, hw, 4 * hw));
            c.threads = static_cast<int>(t);
        } else if (a == "--config")
            c.analysis = value("--config");
        else if (a == "--restart")
            c.restart = value("--restart");
        else if (a == "--restart-force")
            c.restart_force = true;
        else if (a == "--write-config")
            c.write_config = value("--write-config");
        else if (a == "--until") {
            const std::string v = value("--until");
            char* end = nullptr;
            c.until = std::strtod(v.c_str(), &end);
            if (v.empty() || *end != '\0' || !(c.until >= 0))
                throw ConfigError(
                    fmt::format("--until expects a time in s (a number >= 0), got '{}'", v));
        } else if (a == "--stop-at") {
            const std::string v = value("--stop-at");
            try {
                c.stop_at = gmix::bench::whole_int("--stop-at", v, 1, INT64_MAX);
            } catch (const ConfigError&) {
                throw ConfigError(fmt::format("--stop-at expects a step number >= 1, got '{}'", v));
            }
        } else if (a == "--markdown")
            c.markdown = true;
        else if (!a.empty() && a[0] == '-')
            throw ConfigError(fmt::format("unknown option '{}'; try 'gmix --help'", a));
        else if (c.config.empty())
            c.config = a;
        else
            throw ConfigError(fmt::format("unexpected argument '{}'", a));
    }
    return c;
}

void load_plugins(PluginRegistry& reg) {
    reg.scan(PluginRegistry::default_dirs());
    for (const auto& w : reg.warnings()) fmt::print(stderr, "gmix: warning: {}\n", w);
}

int cmd_plugins() {
    PluginRegistry reg;
    load_plugins(reg);
    fmt::print("{:<11} {:<24} {:<8} {}\n", "kind", "name", "version", "summary");
    for (Kind k : {Kind::contact, Kind::geometry, Kind::integrator, Kind::observer})
        for (const auto& c : reg.components())
            if (c.kind == k)
                fmt::print("{:<11} {:<24} {:<8} {}\n{:<45}file: {}\n", kind_name(c.kind), c.name,
                           c.version, c.summary, "", c.file);
    if (reg.components().empty())
        fmt::print("(no plugins found; searched: {})\n",
                   fmt::join(PluginRegistry::default_dirs(), ", "));
    return 0;
}

int cmd_describe(const Cli& cli) {
    if (cli.config.empty()) throw ConfigError("usage: gmix describe NAME");
    PluginRegistry reg;
    load_plugins(reg);
    const ComponentInfo* info = nullptr;
    for (const auto& c : reg.components())
        if (c.name == cli.config) info = &c;
    if (!info) {
        std::vector<std::string> all;
        for (const auto& c : reg.components()) all.push_back(c.name);
        const std::string n = nearest(cli.config, all);
        throw ConfigError(fmt::format("no component named '{}'{}; 'gmix plugins' lists them",
                                      cli.config,
                                      n.empty() ? "" : fmt::format(" (did you mean '{}'?)", n)));
    }
    Params p = Params::describe_mode(info->name);
    std::string note;
    try {
        ComponentPtr c = reg.create(info->kind, info->name, p);
    } catch (const std::exception& e) {
        note = e.what();
    }
    if (cli.markdown) {
        fmt::print("### `{}` ({})\n\n{}\n\n", info->name, kind_name(info->kind), info->summary);
        fmt::print("| key | type | default | constraint | meaning |\n|---|---|---|---|---|\n");
        for (const auto& d : p.docs())
            fmt::print("| `{}` | {} | {} | {} | {} |\n", d.path, d.type, d.def, d.check, d.doc);
        fmt::print("\n");
    } else {
        fmt::print("{} ({}, plugin {} {}, {})\n  {}\n\n", info->name, kind_name(info->kind),
                   info->plugin, info->version, info->file, info->summary);
        for (const auto& d : p.docs()) {
            fmt::print("  {:<26} {:<12} default {:<16} {}\n", d.path, d.type, d.def, d.check);
            if (!d.doc.empty()) fmt::print("  {:<26} {}\n", "", d.doc);
        }
    }
    if (!note.empty()) fmt::print(stderr, "gmix: note: describe stopped early: {}\n", note);
    return 0;
}

/// Write text to path unless the file already holds exactly that text (its time stamp then
/// stays, so workflow engines do not rerun what depends on it); atomic via a temporary file.
void write_config(const std::string& path, const std::string& text) {
    {
        std::ifstream in(path, std::ios::binary);
        if (in) {
            std::ostringstream old;
            old << in.rdbuf();
            if (old.str() == text) return;
        }
    }
    const fs::path p(path);
    std::error_code ec;
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out)
            throw ConfigError(fmt::format("--write-config {}: cannot write '{}' ({})", path, tmp,
                                          std::strerror(errno)));
    }
    fs::rename(tmp, p, ec);
    if (ec)
        throw ConfigError(fmt::format("--write-config {}: cannot rename '{}' into place ({})", path,
                                      tmp, ec.message()));
}

int cmd_run(const Cli& cli, bool check_only) {
    if (cli.config.empty())
        throw ConfigError(fmt::format("usage: gmix {} CONFIG", check_only ? "check" : "run"));
    Params root = Params::from_file(cli.config);
    for (const auto& s : cli.sets) root.set_override(s);
    PluginRegistry reg;
    load_plugins(reg);
    BuildOptions opt;
    opt.check_only = check_only;
    opt.threads = cli.threads;
    // gmix check builds with the output folder a run would use (components check it), and
    // writes nothing
    opt.out_dir =
        cli.out.empty() ? (fs::path("out") / fs::path(cli.config).stem()).string() : cli.out;
    opt.stop_flag = &g_stop;
    opt.stop_at = cli.stop_at;
    if (cli.restart_force && cli.restart.empty())
        throw ConfigError("--restart-force needs --restart CHECKPOINT");
    if (std::isfinite(cli.until))
        throw ConfigError("--until belongs to gmix analyze (the frames of a trajectory up to a "
                          "time); a run ends at time.end");
    if (!cli.write_config.empty() && !check_only)
        throw ConfigError("--write-config belongs to gmix check (gmix check CONFIG --set ... "
                          "--write-config FILE)");
#ifdef GMIX_HAVE_OPENMP
    if (cli.threads > 0) omp_set_num_threads(cli.threads);
#endif
    auto scene = Scene::build(root, reg, opt);
    if (!cli.restart.empty()) scene->load_checkpoint(cli.restart, cli.restart_force);
    std::cout << scene->composition_report();
    std::cout.flush();
    if (check_only) {
        fmt::print("check: {} is valid ({} particles, {} steps of {:.4g} s)\n", cli.config,
                   scene->planned_particles(), scene->total_steps(), scene->dt());
        if (!cli.write_config.empty()) write_config(cli.write_config, root.config_yaml());
        return 0;
    }
    // SIGINT/SIGTERM: finish the step, write a checkpoint, stop; repeated signals do not
    // interrupt the checkpoint (SIGKILL still does).
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    const RunSummary s = scene->run();
    if (s.stopped) {
        const std::string why = s.stop_signal ? fmt::format("by signal {} ({})", s.stop_signal,
                                                            strsignal(s.stop_signal))
                                              : fmt::format("by --stop-at {}", cli.stop_at);
        fmt::print(stderr, "gmix: run '{}' stopped {} after step {} (t = {:.6g} s)\n",
                   scene->name(), why, scene->step(), scene->time());
        if (!s.checkpoint.empty())
            fmt::print(stderr,
                       "gmix: checkpoint {}; continue with: gmix run {} --out {} --restart {}\n",
                       s.checkpoint, cli.config, opt.out_dir, s.checkpoint);
        return s.stop_signal ? 128 + s.stop_signal : 0;
    }
    const auto [npp, npw] = scene->active_contacts();
    fmt::print("\nrun '{}' finished\n", scene->name());
    fmt::print("  particles            {}\n", scene->particles().size());
    fmt::print("  steps                {} (dt = {:.4g} s, t = {:.6g} s)\n", s.steps, scene->dt(),
               s.t_end);
    fmt::print("  wall time            {:.3f} s\n", s.wall_seconds);
    fmt::print("  particle-steps/s     {:.4g}\n", s.particle_steps_per_second);
    fmt::print("  ns per particle-step {:.1f}\n",
               s.particle_steps_per_second > 0 ? 1e9 / s.particle_steps_per_second : 0.0);
    if (s.first_step > 0)
        fmt::print("  continued from       step {} ({})\n", s.first_step, cli.restart);
    fmt::print("  neighbour rebuilds   {}\n", s.rebuilds);
    fmt::print("  max overlap seen     {:.3g} R* (every step)\n", scene->max_overlap_ratio());
    for (const auto& q : scene->overlap_phases()) {
        if (q.steps == 0) continue;
        std::int64_t dw = 0;
        std::string where;
        for (std::size_t g = 0; g < q.deep_pw.size(); ++g) {
            dw += q.deep_pw[g];
            if (q.deep_pw[g] > 0)
                where += fmt::format("{}{} {}", where.empty() ? "" : ", ",
                                     scene->geometry_names()[g], q.deep_pw[g]);
        }
        fmt::print("    {:<18} max {:.3g} R* (pairs {:.3g}, walls {:.3g}); contacts over {} R*: "
                   "{} pairs, {} walls{}\n",
                   q.name, std::max(q.max_pp, q.max_pw), q.max_pp, q.max_pw,
                   scene->overlap_count_above(), q.deep_pp, dw,
                   where.empty() ? "" : " (" + where + ")");
        if (!q.where_pp.empty()) fmt::print("      deepest pair  {}\n", q.where_pp);
        if (!q.where_pw.empty()) fmt::print("      deepest wall  {}\n", q.where_pw);
    }
    fmt::print("  contacts at end      {} particle-particle, {} particle-wall (max {})\n", npp, npw,
               s.max_contacts);
    std::string ph;
    for (int k = 0; k < static_cast<int>(Phase::count); ++k)
        if (s.phase_seconds[static_cast<std::size_t>(k)] > 0)
            ph += fmt::format(" {} {:.2f}s", phase_name(static_cast<Phase>(k)),
                              s.phase_seconds[static_cast<std::size_t>(k)]);
    fmt::print("  time per phase      {}\n", ph);
    fmt::print("  results              {}/results.h5\n", opt.out_dir);
    fmt::print("  resolved config      {}/resolved.yaml\n", opt.out_dir);
    if (!s.checkpoint.empty()) fmt::print("  checkpoint           {}\n", s.checkpoint);
    return 0;
}

int cmd_analyze(const Cli& cli) {
    if (cli.config.empty() || cli.analysis.empty())
        throw ConfigError("usage: gmix analyze TRAJECTORY.h5 --config ANALYSIS.yaml [--out DIR]");
    TrajectoryReader traj(cli.config);
    Params root = Params::from_file(cli.analysis);
    for (const auto& s : cli.sets) root.set_override(s);
    PluginRegistry reg;
    load_plugins(reg);
    BuildOptions opt;
    opt.threads = cli.threads;
    opt.offline = &traj;
    opt.analyze_until = cli.until;
    opt.out_dir =
        cli.out.empty() ? (fs::path("out") / fs::path(cli.analysis).stem()).string() : cli.out;
#ifdef GMIX_HAVE_OPENMP
    if (cli.threads > 0) omp_set_num_threads(cli.threads);
#endif
    auto scene = Scene::build(root, reg, opt);
    std::cout << scene->composition_report();
    const RunSummary s = scene->analyze();
    fmt::print("\nanalysis '{}' of {} finished\n", scene->name(), cli.config);
    fmt::print("  frames               {} (t = {:.6g} .. {:.6g} s, dt = {:.4g} s)\n", s.steps,
               traj.times().front(), traj.times().back(), traj.dt());
    fmt::print("  wall time            {:.3f} s\n", s.wall_seconds);
    fmt::print("  results              {}/results.h5\n", opt.out_dir);
    return 0;
}

/// Run a Python tool of the project (build tree or share/gmix) with the remaining arguments.
[[noreturn]] void exec_python_tool(const char* what, const std::string& rel_install,
                                   const std::string& rel_source, int argc, char** argv,
                                   const std::string& needs) {
    const fs::path exe = fs::canonical("/proc/self/exe");
    const fs::path dir = exe.parent_path();
    std::string script;
    for (const fs::path& c : {dir / "../share/gmix" / rel_install, dir / "../.." / rel_source,
                              fs::path(GMIX_SOURCE_DIR) / rel_source})
        if (fs::exists(c)) {
            script = fs::canonical(c).string();
            break;
        }
    if (script.empty())
        throw ConfigError(fmt::format("gmix {}: cannot find {} (install share/gmix/{})", what,
                                      fs::path(rel_source).filename().string(), rel_install));
    // Debian's python3 (with python3-h5py, -matplotlib, snakemake); GMIX_PYTHON picks another
    const char* py = std::getenv("GMIX_PYTHON");
    std::vector<std::string> args{py && *py ? py : "/usr/bin/python3", script};
    for (int k = 2; k < argc; ++k) args.emplace_back(argv[k]);
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    setenv("GMIX_EXE", exe.c_str(), 1);
    std::fflush(stdout);
    execvp(cargs[0], cargs.data());
    throw ConfigError(fmt::format("gmix {}: cannot run {}: {} ({})", what, cargs[0],
                                  std::strerror(errno), needs));
}

} // namespace

int main(int argc, char** argv) {
    // a size-limited file (ulimit -f) then fails a write with EFBIG instead of killing gmix
    std::signal(SIGXFSZ, SIG_IGN);
    try {
        if (argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
                          !std::strcmp(argv[1], "help"))) {
            std::fputs(kUsage, stdout);
            return 0;
        }
        if (argc >= 3 && !std::strcmp(argv[1], "bench") &&
            (!std::strcmp(argv[2], "--help") || !std::strcmp(argv[2], "-h"))) {
            std::fputs(command_usage("bench").c_str(), stdout);
            return 0;
        }
        if (argc >= 2 && !std::strcmp(argv[1], "bench")) {
            std::vector<std::string> rest(argv + std::min(argc, 3), argv + argc);
            const std::string what = argc >= 3 ? argv[2] : "";
            if (what == "accuracy") return bench::accuracy(rest);
            if (what == "scenes") return bench::scenes(rest);
            throw ConfigError(
                fmt::format("unknown benchmark '{}'; available: accuracy, scenes", what));
        }
        if (argc >= 2 && !std::strcmp(argv[1], "plot"))
            exec_python_tool("plot", "plots/gmix_plot.py", "apps/plots/gmix_plot.py", argc, argv,
                             "install python3-matplotlib and python3-h5py");
        if (argc >= 2 && !std::strcmp(argv[1], "study"))
            exec_python_tool("study", "study/gmix_study.py", "apps/study/gmix_study.py", argc, argv,
                             "install snakemake, python3-h5py and python3-matplotlib");
        const Cli cli = parse(argc, argv);
        if (cli.command == "analyze" || cli.command == "analyse") return cmd_analyze(cli);
        if (cli.command == "run") return cmd_run(cli, false);
        if (cli.command == "check") return cmd_run(cli, true);
        if (cli.command == "plugins") return cmd_plugins();
        if (cli.command == "describe") return cmd_describe(cli);
        if (cli.command == "version" || cli.command == "--version") {
            fmt::print("gmix {} ({})\n", GMIX_VERSION_STRING, GMIX_BUILD_ID);
            return 0;
        }
        const std::string n = nearest(cli.command, {"run", "check", "analyze", "plot", "study",
                                                    "plugins", "describe", "version"});
        throw ConfigError(fmt::format("unknown command '{}'{}; try 'gmix --help'", cli.command,
                                      n.empty() ? "" : fmt::format(" (did you mean '{}'?)", n)));
    } catch (const ConfigError& e) {
        fmt::print(stderr, "gmix: error: {}\n", e.what());
        return 2;
    } catch (const RuntimeError& e) {
        fmt::print(stderr, "gmix: error: {}\n", e.what());
        return 3;
    } catch (const std::exception& e) {
        fmt::print(stderr, "gmix: error: {}\n", e.what());
        return 1;
    }
}
