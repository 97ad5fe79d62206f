// gmix: the command-line program. Plugins are loaded at run time; gmix links none of them.
#include "accuracy_quote.hpp"
#include "cli.hpp"

#include <gmix/core/version.hpp>
#include <gmix/io/trajectory.hpp>
#include <gmix/plugin/build_id.hpp>
#include <gmix/scene/scene.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <functional>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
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
  analyze TRAJECTORY --config ANALYSIS.yaml [--out DIR] [--until T] [--reader NAME]
          [--set key.path=value]...
                      run the observers of ANALYSIS.yaml (species:, geometry:, observers:) on
                      the frames of a trajectory (default reader h5md: what h5md_writer
                      writes; gmix plugins lists the readers); results.h5 in DIR (default
                      out/<analysis name>) as a run would write them; --until T uses only the
                      frames at t <= T s (a shorter run from the same frames)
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
  calibrate CALIBRATION.yaml [--cores N] [--slurm] [--table-only] [--fit-only] [--out DIR]
                      contact parameters fitted to calibration tests (angles of repose):
                      a design of runs as studies, response surfaces, the parameters with
                      their covariance, figures and a YAML snippet (see docs/calibration.md)
  plugins             list every loaded component: kind, name, version, file, summary
  describe NAME [--markdown]
                      the YAML keys of component NAME: type, default, constraint, meaning
  bench accuracy [--out DIR] [--quick]
  bench scenes [--scene static_bed,hsbr] [--threads 1,2] [--repeat 3] [--steps 2000]
               [--warm 200] [--variant NAME:key=v;key=v]... [--set key=v] [--data DIR]
               [--peers liggghts,lammps] [--quick]
  bench machine [--threads 1,2] [--repeat 7] [--quick] [--out DIR]
                      time step and stiffness sweep of Hertz impacts: errors and cost
  version             print the version and build id

Plugins are searched in GMIX_PLUGIN_PATH and in lib/gmix/plugins next to the gmix library.
Exit codes: 0 success, 1 I/O error (e.g. disk full), 2 bad input (config, plugin, command line,
checkpoint), 3 the run became unstable, 128+N stopped by signal N (checkpoint written).
)";

struct Cli {
    std::string command, config;
    std::vector<std::string> sets;
    std::string out;
    int threads = 0;
    bool markdown = false;
    std::string restart, analysis, write_config, check_json, reader = "h5md";
    double until = INFINITY;
    bool restart_force = false;
    std::int64_t stop_at = -1;
    std::vector<std::string> bench_args; // everything after 'gmix bench accuracy|scenes'
};

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int sig) {
    if (g_stop == 0) g_stop = sig; // later signals are ignored: the checkpoint is finished
}

/// A CLI11 check that returns our own one-line message (empty when the value is good).
CLI::Validator check_with(std::string what, std::function<std::string(const std::string&)> f) {
    return CLI::Validator([f = std::move(f)](std::string& v) { return f(v); }, std::move(what));
}

/// A path option must not be empty ('--out ""' would silently mean the default).
CLI::Validator non_empty(std::string opt) {
    return check_with("", [opt](const std::string& v) -> std::string {
        return v.empty() ? fmt::format("{} needs a path, got ''", opt) : "";
    });
}

int hardware_threads() {
#ifdef GMIX_HAVE_OPENMP
    return std::max(1, omp_get_num_procs());
#else
    return std::max(1, static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)));
#endif
}

CLI::Validator threads_check() {
    return check_with("1..4xCPUs", [](const std::string& v) -> std::string {
        std::int64_t t = 0;
        try {
            t = gmix::app::whole_int("--threads", v, 1, std::int64_t{1} << 30);
        } catch (const ConfigError&) {
            return fmt::format("--threads expects a positive integer, got '{}'", v);
        }
        const int hw = hardware_threads();
        if (t > 4 * hw)
            return fmt::format("--threads {} is more than 4 x the {} processors of this machine; "
                               "use --threads {} or fewer",
                               t, hw, 4 * hw);
        return "";
    });
}

/// The gmix command line (CLI11): one subcommand per command, each with its own options and
/// --help. Unknown options are collected (allow_extras) so that the error can name the command
/// that owns them or the nearest option of this one.
struct CommandLine {
    CLI::App app{"gmix: discrete element simulation of granular flow and mixing", "gmix"};
    Cli cli;
    std::string threads_text, stop_at_text, until_text;

    void common(CLI::App* sub, bool sets, bool out, bool threads) {
        sub->allow_extras();
        if (sets)
            sub->add_option("--set", cli.sets,
                            "override a config key (key.path=value; list entries by index, "
                            "name or model)")
                ->type_name("KEY=VALUE")
                ->expected(1)
                ->allow_extra_args(false)
                ->take_all();
        if (out)
            sub->add_option("--out", cli.out, "output folder (default out/<config name>)")
                ->type_name("DIR")
                ->check(non_empty("--out"));
        if (threads)
            sub->add_option("--threads", threads_text,
                            "OpenMP threads (results do not depend on it)")
                ->type_name("N")
                ->check(threads_check());
    }

    /// gmix check: validate, run nothing; optionally the runnable config and a JSON summary.
    void add_check() {
        auto* check = app.add_subcommand(
            "check", "validate everything (plugins, keys, placement, gaps, time step), run "
                     "nothing");
        check->add_option("config", cli.config, "the scene (YAML)")
            ->required()
            ->type_name("CONFIG");
        common(check, true, true, true);
        check
            ->add_option("--write-config", cli.write_config,
                         "write CONFIG with the overrides applied (untouched when it already "
                         "holds the same text)")
            ->type_name("FILE")
            ->check(non_empty("--write-config"));
        check
            ->add_option("--json", cli.check_json,
                         "write what the check found as JSON (particles, steps, dt, memory "
                         "estimate): what the study workflow reads")
            ->type_name("FILE")
            ->check(non_empty("--json"));
    }

    CommandLine() {
        app.require_subcommand(1);
        app.set_version_flag("--version", std::string("gmix ") + GMIX_VERSION_STRING + " (" +
                                              GMIX_BUILD_ID + ")");
        auto* run = app.add_subcommand(
            "run", "build the scene from CONFIG (YAML) and run it; results.h5 and resolved.yaml "
                   "go to --out. SIGINT/SIGTERM write a checkpoint and stop (exit 128+signal).");
        run->add_option("config", cli.config, "the scene (YAML)")->required()->type_name("CONFIG");
        common(run, true, true, true);
        run->add_option("--restart", cli.restart, "continue from this checkpoint (bitwise exact)")
            ->type_name("CHECKPOINT")
            ->check(non_empty("--restart"));
        run->add_flag("--restart-force", cli.restart_force,
                      "continue from a checkpoint of another time step (time goes on)");
        run->add_option("--stop-at", stop_at_text, "write a checkpoint after this step and stop")
            ->type_name("STEP")
            ->check(check_with("STEP>=1", [](const std::string& v) -> std::string {
                try {
                    gmix::app::whole_int("--stop-at", v, 1, INT64_MAX);
                } catch (const ConfigError&) {
                    return fmt::format("--stop-at expects a step number >= 1, got '{}'", v);
                }
                return "";
            }));
        add_check();
        auto* analyze = app.add_subcommand(
            "analyze", "run the observers of --config on the frames of a trajectory written by "
                       "h5md_writer; results.h5 as a run would write them");
        analyze->alias("analyse");
        analyze->add_option("trajectory", cli.config, "trajectory file (H5MD by default)")
            ->required()
            ->type_name("TRAJECTORY");
        analyze
            ->add_option("--reader", cli.reader,
                         "trajectory reader plugin (default h5md; gmix plugins lists them)")
            ->type_name("NAME")
            ->check(non_empty("--reader"));
        analyze
            ->add_option("--config", cli.analysis, "analysis config (species, geometry, observers)")
            ->required()
            ->type_name("ANALYSIS.yaml");
        common(analyze, true, true, true);
        analyze->add_option("--until", until_text, "use only the frames at t <= T s")
            ->type_name("T")
            ->check(check_with("T>=0", [](const std::string& v) -> std::string {
                char* end = nullptr;
                const double t = std::strtod(v.c_str(), &end);
                if (v.empty() || *end != '\0' || !(t >= 0))
                    return fmt::format("--until expects a time in s (a number >= 0), got '{}'", v);
                return "";
            }));
        auto* plugins = app.add_subcommand(
            "plugins", "list every loaded component: kind, name, version, file, summary");
        plugins->allow_extras();
        auto* describe = app.add_subcommand(
            "describe", "the YAML keys of component NAME: type, default, constraint, meaning");
        describe->add_option("name", cli.config, "component name ('gmix plugins' lists them)")
            ->required()
            ->type_name("NAME");
        describe->add_flag("--markdown", cli.markdown, "a Markdown table");
        describe->allow_extras();
        auto* version = app.add_subcommand("version", "print the version and build id");
        version->allow_extras();
        auto* bench = app.add_subcommand("bench", "benchmarks: accuracy, scenes, machine");
        bench->require_subcommand(1);
        bench->allow_extras();
        bench
            ->add_subcommand("accuracy",
                             "time step and stiffness sweep of Hertz impacts: errors and cost")
            ->prefix_command()
            ->footer("options: [--out DIR] [--quick]\n");
        bench->add_subcommand("scenes", "throughput of the peers' scenes (medians, ratios)")
            ->prefix_command()
            ->footer("options: [--scene static_bed,hsbr] [--threads 1,2] [--repeat 3] [--steps "
                     "2000] [--warm 200]\n  [--variant NAME:key=v;key=v]... [--set key=v] [--data "
                     "DIR] [--peers liggghts,lammps] [--quick] [--out DIR]\n");
        bench
            ->add_subcommand("machine", "this machine's memory bandwidth and peak flop rate "
                                        "(for the roofline)")
            ->prefix_command()
            ->footer("options: [--threads 1,2] [--repeat 7] [--quick] [--out DIR]\n");
        app.footer("Plugins are searched in GMIX_PLUGIN_PATH and in lib/gmix/plugins next to the "
                   "gmix library.\nExit codes: 0 success, 1 I/O error, 2 bad input, 3 unstable "
                   "run, 128+N stopped by signal N.\n");
    }

    /// The subcommand that was given (bench: its benchmark), after a successful parse.
    CLI::App* chosen() const {
        auto subs = app.get_subcommands();
        return subs.empty() ? nullptr : subs.front();
    }

    /// An extra argument as one clear error: an option of another command, a misspelt option,
    /// or a second positional argument.
    [[noreturn]] static void reject_extra(const CLI::App& app, const CLI::App& sub,
                                          const std::string& a) {
        const std::string cmd = sub.get_name();
        if (a.size() > 1 && a[0] == '-') {
            const std::string opt = a.substr(0, a.find('='));
            for (const CLI::App* other : app.get_subcommands({}))
                if (other != &sub && other->get_option_no_throw(opt))
                    throw ConfigError(fmt::format("{} belongs to gmix {}, not gmix {}; see 'gmix "
                                                  "{} --help'",
                                                  opt, other->get_name(), cmd, cmd));
            std::vector<std::string> names;
            for (const CLI::Option* o : sub.get_options())
                for (const auto& l : o->get_lnames()) names.push_back("--" + l);
            const std::string n = nearest(opt, names);
            throw ConfigError(
                fmt::format("unknown option '{}' for gmix {}{}; try 'gmix {} --help'", opt, cmd,
                            n.empty() ? "" : fmt::format(" (did you mean '{}'?)", n), cmd));
        }
        throw ConfigError(
            fmt::format("unexpected argument '{}' for gmix {}; try 'gmix {} --help'", a, cmd, cmd));
    }

    /// Parse argv into cli; help and version print and return their exit code in `done`.
    bool parse(int argc, char** argv, int& done) {
        try {
            app.parse(argc, argv);
        } catch (const CLI::Success& e) {
            done = app.exit(e);
            return false;
        } catch (const CLI::ParseError& e) {
            const CLI::App* sub = chosen();
            const std::string cmd = sub ? sub->get_name() : "";
            const std::string help = sub ? fmt::format("gmix {} --help", cmd) : "gmix --help";
            std::string msg = e.what();
            if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
                // "--out: 1 required TEXT missing" -> our wording
                const auto colon = msg.find(':');
                msg = fmt::format("option {} needs a value",
                                  colon == std::string::npos ? msg : msg.substr(0, colon));
            } else if (dynamic_cast<const CLI::RequiredError*>(&e) && sub &&
                       sub->get_subcommands().empty() && !sub->get_subcommands({}).empty()) {
                std::vector<std::string> names;
                for (const CLI::App* k : sub->get_subcommands({})) names.push_back(k->get_name());
                const auto extra = sub->remaining();
                msg = extra.empty()
                          ? fmt::format("usage: gmix {} {} [options]", cmd, fmt::join(names, "|"))
                          : fmt::format("unknown benchmark '{}'; available: {}", extra.front(),
                                        fmt::join(names, ", "));
            } else if (dynamic_cast<const CLI::RequiredError*>(&e) && sub) {
                std::string usage;
                for (const CLI::Option* o : sub->get_options())
                    if (o->get_required())
                        usage +=
                            " " + (o->get_positional() ? o->get_type_name()
                                                       : o->get_name() + " " + o->get_type_name());
                msg = fmt::format("usage: gmix {}{} [options]", cmd, usage);
            } else if (dynamic_cast<const CLI::ValidationError*>(&e)) {
                // "--threads: <our message>" -> our message, which says what to give
                const auto p = msg.find(": ");
                if (p != std::string::npos && msg.rfind("--", 0) == 0) msg = msg.substr(p + 2);
                throw ConfigError(msg);
            }
            throw ConfigError(fmt::format("{}; see '{}'", msg, help));
        }
        CLI::App* sub = chosen();
        cli.command = sub->get_name();
        if (cli.command == "bench") {
            CLI::App* which = sub->get_subcommands().front();
            cli.config = which->get_name();
            cli.bench_args = which->remaining();
        } else {
            for (const auto& a : sub->remaining()) reject_extra(app, *sub, a);
        }
        if (!threads_text.empty()) cli.threads = static_cast<int>(std::stol(threads_text));
        if (!stop_at_text.empty()) cli.stop_at = std::stoll(stop_at_text);
        if (!until_text.empty()) cli.until = std::strtod(until_text.c_str(), nullptr);
        return true;
    }
};

/// The output folder may exist (a rerun) but must not be a file.
void check_out_dir(const std::string& dir) {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw ConfigError(fmt::format("--out {}: this is a file, not a folder; give a folder "
                                      "(it is created if missing)",
                                      dir));
}

void load_plugins(PluginRegistry& reg) {
    reg.scan(PluginRegistry::default_dirs());
    for (const auto& w : reg.warnings()) fmt::print(stderr, "gmix: warning: {}\n", w);
}

int cmd_plugins() {
    PluginRegistry reg;
    load_plugins(reg);
    fmt::print("{:<11} {:<24} {:<8} {}\n", "kind", "name", "version", "summary");
    for (Kind k : {Kind::contact, Kind::geometry, Kind::integrator, Kind::observer, Kind::source,
                   Kind::reader})
        for (const auto& c : reg.components())
            if (c.kind == k) {
                fmt::print("{:<11} {:<24} {:<8} {}\n{:<45}file: {}\n", kind_name(c.kind), c.name,
                           c.version, c.summary, "", c.file);
                if (!c.parts.empty()) fmt::print("{:<45}laws: {}\n", "", fmt::join(c.parts, ", "));
            }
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
void write_file(const char* option, const std::string& path, const std::string& text) {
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
    if (fs::is_directory(p, ec))
        throw ConfigError(fmt::format("{} {}: this is a folder; give a file name", option, path));
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out)
            throw ConfigError(fmt::format("{} {}: cannot write '{}' ({})", option, path, tmp,
                                          std::strerror(errno)));
    }
    fs::rename(tmp, p, ec);
    if (ec) {
        std::error_code ignored;
        fs::remove(tmp, ignored);
        throw ConfigError(fmt::format("{} {}: cannot rename '{}' into place ({})", option, path,
                                      tmp, ec.message()));
    }
}

/// The accuracy map gmix check quotes: $GMIX_ACCURACY_MAP, else the installed one (none: "").
std::string accuracy_map_path() {
    if (const char* e = std::getenv("GMIX_ACCURACY_MAP"); e && *e) {
        if (!fs::exists(e))
            throw ConfigError(fmt::format("GMIX_ACCURACY_MAP={}: no such file (unset it to use the "
                                          "installed map)",
                                          e));
        return e;
    }
    const fs::path p =
        fs::canonical("/proc/self/exe").parent_path() / "../share/gmix/accuracy/accuracy_map.yaml";
    return fs::exists(p) ? fs::canonical(p).string() : std::string();
}

/// The scene config of gmix run/check with the --set overrides (a study file is refused).
Params load_scene_config(const Cli& cli) {
    Params root = Params::from_file(cli.config);
    if (root.has("study") && root.has("base") && root.has("axes"))
        throw ConfigError(fmt::format("{}: this is a study file (it has study:, base: and axes:), "
                                      "not a scene; run it with: gmix study {}",
                                      cli.config, cli.config));
    for (const auto& s : cli.sets) root.set_override(s);
    return root;
}

/// The build options of gmix run/check from the command line.
BuildOptions run_options(const Cli& cli, bool check_only) {
    BuildOptions opt;
    opt.check_only = check_only;
    opt.threads = cli.threads;
    // gmix check builds with the output folder a run would use (components check it), and
    // writes nothing
    opt.out_dir =
        cli.out.empty() ? (fs::path("out") / fs::path(cli.config).stem()).string() : cli.out;
    check_out_dir(opt.out_dir);
    opt.stop_flag = &g_stop;
    opt.stop_at = cli.stop_at;
    if (cli.restart_force && cli.restart.empty())
        throw ConfigError("--restart-force needs --restart CHECKPOINT");
    return opt;
}

/// A JSON string literal.
std::string json_string(const std::string& v) {
    std::string o = "\"";
    for (char c : v) {
        if (c == '"' || c == '\\') o += '\\';
        if (static_cast<unsigned char>(c) < 0x20)
            o += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
        else
            o += c;
    }
    return o + "\"";
}

/// What gmix check --json writes: the numbers a workflow needs to plan a run.
std::string check_json(const Cli& cli, const Scene& scene) {
    return fmt::format("{{\n \"config\": {},\n \"name\": {},\n \"particles\": {},\n "
                       "\"steps\": {},\n \"dt\": {:.17g},\n \"memory_mb\": {:.6g}\n}}\n",
                       json_string(cli.config), json_string(scene.name()),
                       scene.planned_particles(), scene.total_steps(), scene.dt(),
                       scene.memory_estimate_mb());
}

/// How many MPI processes gmix was started as (mpirun -np N), from the launcher's environment.
int launched_processes() {
    for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"})
        if (const char* v = std::getenv(var); v && std::atoi(v) > 1) return std::atoi(v);
    return 1;
}

/// Started as several processes by a gmix built without MPI: each would run the whole case
/// into the same output folder, so gmix refuses before it reads anything.
void refuse_several_processes(int n) {
    if (n > 1 && !processes::available())
        throw ConfigError(fmt::format(
            "gmix run was started as {} MPI processes, but this gmix was built without MPI "
            "(configure with -DGMIX_MPI=ON for a distributed run), and {} copies would write "
            "the same output folder; start it without mpirun and give threads with --threads N "
            "(a study spreads its cases over processes or Slurm jobs)",
            n, n));
}

/// What the accuracy map says about the config's settings, next to the time-step report.
void quote_accuracy_map(std::string& report, const Params& root, const PluginRegistry& reg) {
    const std::string map = accuracy_map_path();
    if (map.empty()) return;
    std::string quote;
    try {
        quote = accuracy_quote(root.resolved_yaml(), map,
                               [&](const std::string& block, const std::string& model) {
                                   if (block != "contact") return std::vector{model};
                                   return reg.parts(Kind::contact, model);
                               });
    } catch (const std::runtime_error& e) {
        throw ConfigError(e.what());
    }
    const auto at = report.find("\n  checks every ");
    report.insert(at == std::string::npos ? report.size() : at + 1, quote);
}

int run_case(const Cli& cli, bool check_only, int nproc);

int cmd_run(const Cli& cli, bool check_only) {
    if (cli.config.empty())
        throw ConfigError(fmt::format("usage: gmix {} CONFIG", check_only ? "check" : "run"));
    const int nproc = check_only ? 1 : launched_processes();
    refuse_several_processes(nproc);
    if (nproc == 1) return run_case(cli, check_only, 1);
    // a distributed run: an error on one process takes them all down (none is left waiting)
    processes::start();
    const int code = app::with_exit_codes([&] { return run_case(cli, false, nproc); });
    if (code != 0 && code < 128) processes::abort(code);
    processes::stop();
    return code;
}

int run_case(const Cli& cli, bool check_only, int nproc) {
    Params root = load_scene_config(cli);
    PluginRegistry reg;
    load_plugins(reg);
    const BuildOptions opt = run_options(cli, check_only);
#ifdef GMIX_HAVE_OPENMP
    if (cli.threads > 0) omp_set_num_threads(cli.threads);
#endif
    auto scene = Scene::build(root, reg, opt);
    if (!cli.restart.empty()) scene->load_checkpoint(cli.restart, cli.restart_force);
    if (nproc > 1) scene->distribute();
    std::string report = scene->composition_report();
    if (check_only) quote_accuracy_map(report, root, reg);
    if (scene->process() == 0) std::cout << report;
    std::cout.flush();
    if (check_only) {
        fmt::print("check: {} is valid ({} particles, {} steps of {:.4g} s)\n", cli.config,
                   scene->planned_particles(), scene->total_steps(), scene->dt());
        if (!cli.write_config.empty())
            write_file("--write-config", cli.write_config, root.config_yaml());
        if (!cli.check_json.empty()) write_file("--json", cli.check_json, check_json(cli, *scene));
        return 0;
    }
    const RunSummary s = scene->run();
    if (scene->process() != 0) return s.stopped && s.stop_signal ? 128 + s.stop_signal : 0;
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
    fmt::print("  particles            {}\n",
               nproc > 1 ? scene->planned_particles() : scene->particles().size());
    if (nproc > 1)
        fmt::print("  processes            {} (contacts below: the first one's)\n    {}\n", nproc,
                   s.processes);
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
        fmt::print("      contact-steps {:.4g}: {:.3g} above {} R*, {:.3g} above {} R*; mean depth "
                   "{:.3g} R* (pairs {:.3g}, walls {:.3g})\n",
                   static_cast<double>(q.contact_steps[0] + q.contact_steps[1]),
                   q.fraction_above(false), scene->overlap_count_above(), q.fraction_above(true),
                   scene->overlap_deep_above(), q.mean_depth(), q.mean_depth(0), q.mean_depth(1));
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
        throw ConfigError("usage: gmix analyze TRAJECTORY --config ANALYSIS.yaml [--out DIR]");
    Params root = Params::from_file(cli.analysis);
    for (const auto& s : cli.sets) root.set_override(s);
    PluginRegistry reg;
    load_plugins(reg);
    const TrajectoryPtr tp = open_trajectory(reg, cli.reader, cli.config);
    const TrajectoryReader& traj = *tp;
    BuildOptions opt;
    opt.threads = cli.threads;
    opt.offline = &traj;
    opt.analyze_until = cli.until;
    opt.out_dir =
        cli.out.empty() ? (fs::path("out") / fs::path(cli.analysis).stem()).string() : cli.out;
    check_out_dir(opt.out_dir);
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

/// The Python that runs the project's tools: $GMIX_PYTHON, else the first python3 on PATH that
/// imports numpy, h5py and yaml (a virtualenv or pyenv python3 first on PATH often lacks them).
std::string find_python(const char* what, const std::string& needs) {
    if (const char* py = std::getenv("GMIX_PYTHON"); py && *py) return py;
    const char* path = std::getenv("PATH");
    std::stringstream dirs(path ? path : "");
    std::string dir;
    std::vector<std::string> tried;
    while (std::getline(dirs, dir, ':')) {
        if (dir.empty()) continue;
        const fs::path c = fs::path(dir) / "python3";
        if (access(c.c_str(), X_OK) != 0) continue;
        tried.push_back(c.string());
        const std::string probe =
            "'" + c.string() + "' -c 'import numpy, h5py, yaml' > /dev/null 2>&1";
        if (std::system(probe.c_str()) == 0) return c.string();
    }
    throw ConfigError(fmt::format(
        "gmix {}: no python3 on PATH imports numpy, h5py and yaml (tried: {}): {} (Debian: "
        "scripts/setup), or set GMIX_PYTHON to a python3 that has them",
        what, tried.empty() ? std::string("none found") : fmt::format("{}", fmt::join(tried, ", ")),
        needs));
}

/// Run a Python tool of the project (build tree or share/gmix) with the remaining arguments.
[[noreturn]] void exec_python_tool(const char* what, const std::string& rel_install,
                                   const std::string& rel_source, int argc, char** argv,
                                   const std::string& needs) {
    const fs::path exe = fs::canonical("/proc/self/exe");
    const fs::path dir = exe.parent_path();
    std::string script;
    for (const fs::path& c : {dir / "../share/gmix" / rel_install})
        if (fs::exists(c)) {
            script = fs::canonical(c).string();
            break;
        }
    if (script.empty())
        throw ConfigError(fmt::format("gmix {}: cannot find {} (install share/gmix/{})", what,
                                      fs::path(rel_source).filename().string(), rel_install));
    std::vector<std::string> args{find_python(what, needs), script};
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

/// gmix bench WHICH ARGS...: the benchmarks are their own program, gmix-bench, next to gmix.
[[noreturn]] void exec_bench(const std::string& which, const std::vector<std::string>& rest) {
    const fs::path exe = fs::canonical("/proc/self/exe").parent_path() / "gmix-bench";
    std::vector<std::string> args{exe.string(), which};
    args.insert(args.end(), rest.begin(), rest.end());
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    std::fflush(stdout);
    execv(cargs[0], cargs.data());
    throw ConfigError(fmt::format("gmix bench: cannot run '{}': {} (build or install gmix-bench)",
                                  exe.string(), std::strerror(errno)));
}

} // namespace

int main(int argc, char** argv) {
    // a size-limited file (ulimit -f) then fails a write with EFBIG instead of killing gmix
    std::signal(SIGXFSZ, SIG_IGN);
    if (argc >= 2 && !std::strcmp(argv[1], "run")) {
        // SIGINT/SIGTERM: finish the step, write a checkpoint, stop; repeated signals do not
        // interrupt the checkpoint (SIGKILL still does). Installed first, so that a signal
        // during start-up (plugins, placement) still ends with a checkpoint after step 1.
        struct sigaction sa {};
        sa.sa_handler = on_stop_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = 0;
        sigaction(SIGINT, &sa, nullptr);
        sigaction(SIGTERM, &sa, nullptr);
    }
    return app::with_exit_codes([&]() -> int {
        if (argc >= 2 && (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
                          !std::strcmp(argv[1], "help"))) {
            std::fputs(kUsage, stdout);
            return 0;
        }
        if (argc < 2) throw ConfigError("no command given; try 'gmix --help'");
        if (argc >= 2 && !std::strcmp(argv[1], "plot"))
            exec_python_tool("plot", "plots/gmix_plot.py", "apps/plots/gmix_plot.py", argc, argv,
                             "install python3-matplotlib and python3-h5py");
        if (argc >= 2 && !std::strcmp(argv[1], "study"))
            exec_python_tool("study", "study/gmix_study.py", "apps/study/gmix_study.py", argc, argv,
                             "install snakemake, python3-h5py and python3-matplotlib");
        if (argc >= 2 && !std::strcmp(argv[1], "calibrate"))
            exec_python_tool("calibrate", "calibrate/gmix_calibrate.py",
                             "apps/calibrate/gmix_calibrate.py", argc, argv,
                             "install snakemake, python3-numpy, python3-h5py and "
                             "python3-matplotlib");
        {
            const std::string c = argv[1];
            const std::vector<std::string> known{"run",   "check",   "analyze",  "analyse",
                                                 "plot",  "study",   "plugins",  "describe",
                                                 "bench", "version", "calibrate"};
            if (c.empty() ||
                (c[0] != '-' && std::find(known.begin(), known.end(), c) == known.end())) {
                const std::string n = nearest(c, known);
                throw ConfigError(
                    fmt::format("unknown command '{}'{}; try 'gmix --help'", c,
                                n.empty() ? "" : fmt::format(" (did you mean '{}'?)", n)));
            }
        }
        CommandLine line;
        int done = 0;
        if (!line.parse(argc, argv, done)) return done;
        const Cli& cli = line.cli;
        if (cli.command == "analyze") return cmd_analyze(cli);
        if (cli.command == "run") return cmd_run(cli, false);
        if (cli.command == "check") return cmd_run(cli, true);
        if (cli.command == "plugins") return cmd_plugins();
        if (cli.command == "describe") return cmd_describe(cli);
        if (cli.command == "version") {
            fmt::print("gmix {} ({})\n", GMIX_VERSION_STRING, GMIX_BUILD_ID);
            return 0;
        }
        if (cli.command == "bench") exec_bench(cli.config, cli.bench_args);
        throw ConfigError(fmt::format("unknown command '{}'; try 'gmix --help'", cli.command));
    });
}
