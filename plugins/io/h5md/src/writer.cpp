// h5md_writer: particle trajectories in the H5MD layout (HDF5), chunked and optionally compressed,
// flushed after every frame, with an XDMF sidecar so that ParaView opens them as a time series.
// Rows are particles in order of id (a particle keeps its row), so a frame can be read without
// the id column; rows of particles not yet inserted hold NaN (and id -1).
#include "layout.hpp"
#include "reader.hpp"

#include <gmix/analysis/labels.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

namespace {
using namespace gmix;

using h5md::is_int_field;
using h5md::is_scalar_field;
using h5md::kFields;
using h5md::str_attr;

/// One time-dependent H5MD element: step, time and value datasets that grow by one frame.
struct Series {
    hid_t group = -1, step = -1, time = -1, value = -1;
    int cols = 1; // 3 for vectors
    hid_t type = -1;
    std::size_t frames = 0;
};

class H5mdWriter final : public CheckpointFields<H5mdWriter> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit H5mdWriter(Params& p) : sched_(parse_schedule(p, 1000)) {
        file_ = p.get<std::string>("file", "trajectory.h5", any(),
                                   "trajectory file, relative to the output folder");
        if (!p.describing()) {
            const std::string last = std::filesystem::path(file_).filename().string();
            if (file_.empty() || last.empty() || last == "." || last == "..")
                p.fail_key("file", "expected a file name, e.g. trajectory.h5");
        }
        fields_ = p.get<std::vector<std::string>>(
            "fields", {"position", "velocity", "radius", "species", "id"}, any(),
            "per-particle fields: position, velocity, angular_velocity, force, radius, species, "
            "id, labels (m, m/s, rad/s, N, m, index, -, -); labels writes label_axial and "
            "label_radial: 1 red, 0 blue from label_time on, -1 before (docs/methods.md, "
            "Definitions)");
        subset_ = p.choice("subset", "all", {"all", "large"},
                           "all particles, or only those with d > d_large (e.g. high-rate "
                           "tracking of the large class)");
        if (auto d = p.maybe<Real>("d_large", gt(0),
                                   "subset large: diameter threshold (m); "
                                   "default d_v75 of the planned particles"))
            d_large_ = *d;
        level_ = p.get<int>("compression", 4, in_range(0, 9), "gzip level (0: none)");
        group_ = p.get<std::string>("group", "all", any(), "H5MD particle group name");
        if (!p.describing() && (group_.empty() || group_.find('/') != std::string::npos))
            p.fail_key("group", "expected a non-empty HDF5 group name without '/'");
        xdmf_ = p.get<bool>("xdmf", true, any(), "write the XDMF sidecar for ParaView");
        geometry_ = p.get<bool>("geometry", true, any(),
                                "write the geometries' surface triangles at every frame "
                                "(/geometry/<name>; the agitator turns in ParaView)");
        label_time_key_.read(p, "labels: the labelling time t_L (s), as lacey's t_label",
                             "label_time");
        label_time_ = label_time_key_.value;
        own_label_keys_ = p.has("label_axis") || p.has("label_split") ||
                          p.has("label_split_range") || p.has("label_time");
        label_axis_ = p.choice("label_axis", "z", {"x", "y", "z"}, "labels: the vessel axis");
        label_split_ = p.word_or_real("label_split", "midplane", {"midplane", "mass_median"},
                                      label_value_, any(),
                                      "labels: axial split 'midplane' (of label_split_range), "
                                      "'mass_median' or a coordinate (m)");
        if (label_split_.empty()) label_split_ = "value";
        label_range_ = p.get<std::vector<Real>>("label_split_range", {0.0, 0.15}, any(),
                                                "labels: [z_min, z_max] of the vessel (m)");
        if (!p.describing() && (label_range_.size() != 2 || !(label_range_[0] < label_range_[1])))
            p.fail_key("label_split_range", "expected [z_min, z_max] in m with z_min < z_max");
        if (p.describing()) return;
        for (const auto& f : fields_)
            if (std::find(kFields.begin(), kFields.end(), f) == kFields.end())
                p.fail_key("fields", fmt::format("unknown field '{}'; valid: position, velocity, "
                                                 "angular_velocity, force, radius, species, id",
                                                 f));
        if (std::find(fields_.begin(), fields_.end(), "position") == fields_.end())
            fields_.insert(fields_.begin(), "position");
        if (auto it = std::find(fields_.begin(), fields_.end(), "labels"); it != fields_.end()) {
            *it = "label_axial";
            fields_.insert(it + 1, "label_radial");
            if (label_range_.size() != 2) p.fail_key("label_split_range", "expected [min, max]");
        }
        where_ = p.where();
    }
    ~H5mdWriter() override { close(); }
    Schedule schedule() const override { return sched_; }
    void bind(const BindContext& ctx) override {
        if (ctx.out_dir.empty())
            throw ConfigError(fmt::format("{}: h5md_writer needs an output folder (gmix run "
                                          "CONFIG --out DIR)",
                                          where_));
        path_ = (std::filesystem::path(ctx.out_dir) / file_).string();
        tmp_ = path_ + ".part";
        const auto& planned = *ctx.planned_radius;
        if (subset_ == "large" && !std::isfinite(d_large_)) {
            std::vector<std::size_t> idx(planned.size());
            std::iota(idx.begin(), idx.end(), 0);
            std::sort(idx.begin(), idx.end(),
                      [&](auto a, auto b) { return planned[a] < planned[b]; });
            Real tot = 0, acc = 0;
            for (Real r : planned) tot += r * r * r;
            for (std::size_t i : idx) {
                acc += planned[i] * planned[i] * planned[i];
                if (acc >= 0.75 * tot) {
                    d_large_ = 2 * planned[i];
                    break;
                }
            }
        }
        rows_ = 0;
        for (Real r : planned)
            if (subset_ == "all" || 2 * r > d_large_) ++rows_;
        rotation_ = ctx.particles->has_rotation();
        dt_ = ctx.dt;
        bind_labels(ctx);
        for (const auto& sp : *ctx.species) {
            species_names_ += sp.name + "\n";
            species_density_.push_back(sp.density);
        }
        if (!rotation_ &&
            std::find(fields_.begin(), fields_.end(), "angular_velocity") != fields_.end())
            throw ConfigError(fmt::format("{}: field angular_velocity needs a composition with "
                                          "rotation (a friction or rolling model)",
                                          where_));
    }
    std::string report() const override {
        std::size_t per = 0;
        for (const auto& f : fields_) per += is_scalar_field(f) ? 8 : 24;
        return fmt::format("  {}: {} rows x {} B per frame ({:.1f} MB before compression) to {}",
                           where_, rows_, per, 1e-6 * static_cast<double>(rows_ * per), path_);
    }
    void sample(const SceneView& s, const StepInfo& info) override {
        if (file_id_ < 0) open(s);
        const ParticleStore& P = s.particles();
        // rows for particles seen for the first time, in order of id
        fresh_.clear();
        for (std::size_t i = 0; i < P.size(); ++i) {
            const auto id = static_cast<std::size_t>(P.id[i]);
            if (id >= row_of_.size()) row_of_.resize(id + 1, -2);
            if (row_of_[id] == -2)
                row_of_[id] = subset_ == "all" || 2 * P.radius[i] > d_large_ ? -3 : -1;
            if (row_of_[id] == -3) fresh_.push_back(P.id[i]);
        }
        std::sort(fresh_.begin(), fresh_.end());
        for (auto id : fresh_) {
            if (next_row_ >= rows_)
                throw RuntimeError(
                    fmt::format("{}: more particles than planned ({})", where_, rows_));
            row_of_[static_cast<std::size_t>(id)] = static_cast<std::int64_t>(next_row_++);
        }
        if (!fresh_.empty()) { // the time-independent mass of the new rows
            mass_rows_.resize(rows_, NAN);
            for (std::size_t i = 0; i < P.size(); ++i) {
                const std::int64_t r = row_of_[static_cast<std::size_t>(P.id[i])];
                if (r >= 0 && std::isnan(mass_rows_[static_cast<std::size_t>(r)]))
                    mass_rows_[static_cast<std::size_t>(r)] = P.mass[i];
            }
            if (H5Dwrite(mass_ds_, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                         mass_rows_.data()) < 0)
                throw RuntimeError(fmt::format("{}: cannot write '{}' (disk full?)", where_, tmp_));
        }
        if (!from_columns_ && !labelled_ && labels_on() && info.t + 1e-12 >= label_time_) {
            const int ax = label_axis_ == "x" ? 0 : label_axis_ == "y" ? 1 : 2;
            axial_ = labels::split(P, true, ax, label_split_, label_value_, label_range_[0],
                                   label_range_[1])
                         .by_id;
            radial_ = labels::split(P, false, ax, "mass_median", 0, 0, 0).by_id;
            labelled_ = true;
        }
        auto label = [&](const std::vector<std::int8_t>& by, std::int64_t id) -> std::int64_t {
            if (!labelled_ || id < 0 || static_cast<std::size_t>(id) >= by.size()) return -1;
            return by[static_cast<std::size_t>(id)];
        };
        // the labeller's columns, looked up once per frame (not per particle)
        const ExtraColumn* col_axial = from_columns_ ? P.column("label_axial") : nullptr;
        const ExtraColumn* col_radial = from_columns_ ? P.column("label_radial") : nullptr;
        for (auto& [name, se] : series_) {
            buf_.assign(rows_ * static_cast<std::size_t>(se.cols), NAN);
            ibuf_.assign(rows_, -1);
            for (std::size_t i = 0; i < P.size(); ++i) {
                const std::int64_t r = row_of_[static_cast<std::size_t>(P.id[i])];
                if (r < 0) continue;
                const auto k = static_cast<std::size_t>(r);
                auto put3 = [&](const Vec3& v) {
                    buf_[3 * k] = v.x();
                    buf_[3 * k + 1] = v.y();
                    buf_[3 * k + 2] = v.z();
                };
                if (name == "position")
                    put3(P.x[i]);
                else if (name == "velocity")
                    put3(P.v[i]);
                else if (name == "angular_velocity")
                    put3(P.omega[i]);
                else if (name == "force")
                    put3(P.f[i]);
                else if (name == "radius")
                    buf_[k] = P.radius[i];
                else if (name == "species")
                    ibuf_[k] = P.species[i];
                else if (name == "id")
                    ibuf_[k] = P.id[i];
                else if (name == "label_axial")
                    ibuf_[k] = col_axial ? col_axial->integer[i] : label(axial_, P.id[i]);
                else if (name == "label_radial")
                    ibuf_[k] = col_radial ? col_radial->integer[i] : label(radial_, P.id[i]);
            }
            append(se, info.step, info.t,
                   is_int_field(name) ? static_cast<const void*>(ibuf_.data())
                                      : static_cast<const void*>(buf_.data()));
        }
        for (auto& gs : geo_) {
            mesh_.clear();
            s.geometries()[gs.index]->surface_mesh(mesh_);
            if (mesh_.vertices.size() != gs.vertices)
                throw RuntimeError(
                    fmt::format("{}: geometry '{}' changed its mesh size", where_, gs.name));
            buf_.resize(3 * gs.vertices);
            for (std::size_t v = 0; v < gs.vertices; ++v)
                for (int c = 0; c < 3; ++c)
                    buf_[3 * v + static_cast<std::size_t>(c)] = mesh_.vertices[v][c];
            append(gs.se, info.step, info.t, buf_.data(), gs.vertices);
        }
        times_.push_back(info.t);
        steps_.push_back(info.step);
        if (H5Fflush(file_id_, H5F_SCOPE_GLOBAL) < 0)
            throw RuntimeError(fmt::format("{}: cannot write '{}' (disk full?)", where_, tmp_));
        if (xdmf_ && (times_.size() % 20 == 1)) write_xdmf(tmp_, tmp_ + ".xdmf");
    }
    void finish(ResultSink&) override {
        if (file_id_ < 0) return;
        close();
        std::error_code ec;
        std::filesystem::rename(tmp_, path_, ec);
        if (ec)
            throw RuntimeError(fmt::format("{}: cannot rename '{}' to '{}': {}", where_, tmp_,
                                           path_, ec.message()));
        std::filesystem::remove(tmp_ + ".xdmf", ec);
        if (xdmf_) write_xdmf(path_, std::filesystem::path(path_).replace_extension(".xdmf"));
    }

    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("times", s.times_);
        io("steps", s.steps_);
        io("row_of", s.row_of_);
        io("next_row", s.next_row_);
        io("d_large", s.d_large_);
        io("labelled", s.labelled_);
        io("label_axial", s.axial_);
        io("label_radial", s.radial_);
        io.rows("geometry", s.geo_, [](auto& g, auto& col) {
            col("index", g.index);
            col("vertices", g.vertices);
            col("triangles", g.triangles);
            col("name", g.name);
        });
    }
    /// Continue the trajectory: reopen the .part file (or the finished file of a run that is
    /// being extended) and cut it back to the frames written before the checkpoint.
    void load_state(const StateReader& r) override {
        close();
        layout_.clear();
        CheckpointFields::load_state(r);
        for (GeoSeries& gs : geo_) {
            gs.se.cols = 3;
            gs.se.type = H5T_NATIVE_DOUBLE;
        }
        const std::size_t frames = times_.size();
        if (frames == 0) return; // the file is created at the first frame
        namespace fs = std::filesystem;
        if (!fs::exists(tmp_) && fs::exists(path_)) fs::rename(path_, tmp_);
        if (!fs::exists(tmp_))
            throw RuntimeError(fmt::format("{}: the trajectory '{}' of the checkpointed run is "
                                           "missing; restore it, or restart into a new output "
                                           "folder without h5md_writer",
                                           where_, tmp_));
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        std::string why;
        try {
            reopen(frames);
        } catch (const RuntimeError& e) {
            why = e.what();
        }
        if (!why.empty()) {
            // e.g. a write that failed on a full disk left the file inconsistent: keep it aside
            // and start a new trajectory at the restart (the frames before it are in the old
            // file, as far as it can be read)
            close();
            layout_.clear();
            geo_.clear();
            const std::string keep = tmp_ + ".damaged";
            std::error_code ec;
            fs::rename(tmp_, keep, ec);
            std::fprintf(stderr,
                         "gmix: warning: %s; it is kept as '%s' and a new trajectory starts at "
                         "the restart\n",
                         why.c_str(), keep.c_str());
            times_.clear();
            steps_.clear();
            return;
        }
        if (H5Fflush(file_id_, H5F_SCOPE_GLOBAL) < 0)
            throw RuntimeError(fmt::format("{}: cannot write '{}' (disk full?)", where_, tmp_));
        if (xdmf_) write_xdmf(tmp_, tmp_ + ".xdmf");
    }
    void reopen(std::size_t frames) {
        file_id_ = H5Fopen(tmp_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        if (file_id_ < 0)
            throw RuntimeError(
                fmt::format("{}: cannot reopen the trajectory '{}' (damaged?)", where_, tmp_));
        pgroup_ = H5Gopen2(file_id_, ("/particles/" + group_).c_str(), H5P_DEFAULT);
        if (pgroup_ < 0)
            throw RuntimeError(fmt::format("{}: '{}' has no /particles/{}", where_, tmp_, group_));
        mass_ds_ = H5Dopen2(pgroup_, "mass", H5P_DEFAULT);
        mass_rows_.assign(rows_, NAN);
        if (mass_ds_ < 0 || H5Dread(mass_ds_, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                                    mass_rows_.data()) < 0)
            throw RuntimeError(fmt::format("{}: '{}' has no readable mass", where_, tmp_));
        for (const auto& f : fields_) {
            Series se = describe(f);
            se.group = H5Gopen2(pgroup_, f.c_str(), H5P_DEFAULT);
            if (se.group < 0)
                throw RuntimeError(fmt::format("{}: '{}' has no field '{}'", where_, tmp_, f));
            se.step = H5Dopen2(se.group, "step", H5P_DEFAULT);
            se.time = H5Dopen2(se.group, "time", H5P_DEFAULT);
            se.value = H5Dopen2(se.group, "value", H5P_DEFAULT);
            hsize_t have = 0;
            if (se.value >= 0) {
                hid_t sp = H5Dget_space(se.value);
                hsize_t dims[3] = {0, 0, 0};
                H5Sget_simple_extent_dims(sp, dims, nullptr);
                H5Sclose(sp);
                have = dims[0];
            }
            if (se.step < 0 || se.time < 0 || se.value < 0 || have < frames)
                throw RuntimeError(fmt::format("{}: '{}' field '{}' holds {} frames, the "
                                               "checkpoint needs {}",
                                               where_, tmp_, f, have, frames));
            hsize_t d1[1] = {frames}, d3[3] = {frames, rows_, 3};
            if (H5Dset_extent(se.step, d1) < 0 || H5Dset_extent(se.time, d1) < 0 ||
                H5Dset_extent(se.value, d3) < 0)
                throw RuntimeError(
                    fmt::format("{}: cannot cut '{}' back to {} frames", where_, tmp_, frames));
            se.frames = frames;
            series_.emplace_back(f, se);
            layout_.emplace_back(f, se.cols);
        }
        for (auto& gs : geo_) {
            const std::string gp = "/geometry/" + gs.name + "/vertices";
            gs.se.group = H5Gopen2(file_id_, gp.c_str(), H5P_DEFAULT);
            if (gs.se.group < 0)
                throw RuntimeError(fmt::format("{}: '{}' has no {}", where_, tmp_, gp));
            gs.se.step = H5Dopen2(gs.se.group, "step", H5P_DEFAULT);
            gs.se.time = H5Dopen2(gs.se.group, "time", H5P_DEFAULT);
            gs.se.value = H5Dopen2(gs.se.group, "value", H5P_DEFAULT);
            hsize_t d1[1] = {frames}, d3[3] = {frames, gs.vertices, 3};
            if (gs.se.step < 0 || gs.se.time < 0 || gs.se.value < 0 ||
                H5Dset_extent(gs.se.step, d1) < 0 || H5Dset_extent(gs.se.time, d1) < 0 ||
                H5Dset_extent(gs.se.value, d3) < 0)
                throw RuntimeError(
                    fmt::format("{}: cannot cut '{}' back to {} frames", where_, gp, frames));
            gs.se.frames = frames;
        }
    }

private:
    /// Shape and type of a field's H5MD element.
    static Series describe(const std::string& f) {
        Series se;
        se.cols = is_scalar_field(f) ? 1 : 3;
        se.type = is_int_field(f) ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
        return se;
    }
    bool labels_on() const {
        return std::find(fields_.begin(), fields_.end(), "label_axial") != fields_.end();
    }
    /// With a labeller in the scene that sets label_axial and label_radial (mixing_labels), the
    /// labels field writes its columns; otherwise the writer labels by its own keys.
    void bind_labels(const BindContext& ctx) {
        label_time_key_.bind(ctx);
        label_time_ = label_time_key_.value;
        const auto& cols = ctx.label_columns ? *ctx.label_columns : std::vector<std::string>{};
        auto has = [&](const char* c) {
            return std::find(cols.begin(), cols.end(), c) != cols.end();
        };
        from_columns_ = labels_on() && has("label_axial") && has("label_radial");
        if (from_columns_ && own_label_keys_)
            throw ConfigError(fmt::format("{}: the labels come from the scene's labeller "
                                          "(mixing_labels), which sets their time and split; "
                                          "remove label_time, label_axis, label_split and "
                                          "label_split_range here",
                                          where_));
    }
    void open(const SceneView& view) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        std::error_code ec;
        std::filesystem::create_directories(std::filesystem::path(tmp_).parent_path(), ec);
        file_id_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        if (file_id_ < 0)
            throw RuntimeError(
                fmt::format("{}: cannot create '{}' (is the folder writable?)", where_, tmp_));
        write_h5md_header();
        open_particle_group();
        write_masses_and_parameters();
        open_field_series();
        geo_.clear();
        if (geometry_) open_geometry_series(view);
    }
    /// /h5md: version 1.1, creator and author.
    void write_h5md_header() {
        hid_t h5md = H5Gcreate2(file_id_, "/h5md", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        const int version[2] = {1, 1};
        {
            hsize_t two = 2;
            hid_t sp = H5Screate_simple(1, &two, nullptr);
            hid_t a = H5Acreate2(h5md, "version", H5T_NATIVE_INT, sp, H5P_DEFAULT, H5P_DEFAULT);
            H5Awrite(a, H5T_NATIVE_INT, version);
            H5Aclose(a);
            H5Sclose(sp);
        }
        hid_t creator = H5Gcreate2(h5md, "creator", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        str_attr(creator, "name", "gmix");
        str_attr(creator, "version", GMIX_BUILD_ID);
        H5Gclose(creator);
        hid_t author = H5Gcreate2(h5md, "author", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        str_attr(author, "name", "gmix h5md_writer");
        H5Gclose(author);
        H5Gclose(h5md);
    }
    /// /particles/<group> with its box and units.
    void open_particle_group() {
        hid_t parts = H5Gcreate2(file_id_, "/particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        pgroup_ = H5Gcreate2(parts, group_.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        H5Gclose(parts);
        hid_t box = H5Gcreate2(pgroup_, "box", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        {
            hid_t sp = H5Screate(H5S_SCALAR);
            const int dim = 3;
            hid_t a = H5Acreate2(box, "dimension", H5T_NATIVE_INT, sp, H5P_DEFAULT, H5P_DEFAULT);
            H5Awrite(a, H5T_NATIVE_INT, &dim);
            H5Aclose(a);
            H5Sclose(sp);
        }
        str_attr(box, "boundary", "none none none");
        H5Gclose(box);
        str_attr(pgroup_, "units",
                 "position m, velocity m/s, angular_velocity rad/s, force N, "
                 "radius m, time s");
        str_attr(pgroup_, "subset", subset_ == "all" ? "all" : fmt::format("d > {} m", d_large_));
    }
    /// The time-independent mass of each row (NaN until the particle exists) and the run's
    /// parameters for offline analysis (gmix analyze).
    void write_masses_and_parameters() {
        {
            // time-independent: the mass of each row (NaN until the particle exists)
            hsize_t d[1] = {rows_};
            hid_t sp = H5Screate_simple(1, d, nullptr);
            mass_ds_ = H5Dcreate2(pgroup_, "mass", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT,
                                  H5P_DEFAULT);
            H5Sclose(sp);
            mass_rows_.assign(rows_, NAN);
            H5Dwrite(mass_ds_, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, mass_rows_.data());
            str_attr(mass_ds_, "unit", "kg");
            // run parameters for offline analysis (gmix analyze)
            hid_t par = H5Gcreate2(file_id_, "/parameters", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            hid_t ss = H5Screate(H5S_SCALAR);
            hid_t a = H5Acreate2(par, "dt", H5T_NATIVE_DOUBLE, ss, H5P_DEFAULT, H5P_DEFAULT);
            H5Awrite(a, H5T_NATIVE_DOUBLE, &dt_);
            H5Aclose(a);
            H5Sclose(ss);
            str_attr(par, "species_names", species_names_);
            hsize_t ns = species_density_.size();
            hid_t sd = H5Screate_simple(1, &ns, nullptr);
            hid_t dd = H5Dcreate2(par, "species_density", H5T_NATIVE_DOUBLE, sd, H5P_DEFAULT,
                                  H5P_DEFAULT, H5P_DEFAULT);
            H5Dwrite(dd, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, species_density_.data());
            str_attr(dd, "unit", "kg m-3");
            H5Dclose(dd);
            H5Sclose(sd);
            H5Gclose(par);
        }
    }
    /// One step/time/value series per field.
    void open_field_series() {
        for (const auto& f : fields_) {
            Series se = describe(f);
            se.group = H5Gcreate2(pgroup_, f.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            se.step = make(se.group, "step", H5T_NATIVE_INT64, 0);
            se.time = make(se.group, "time", H5T_NATIVE_DOUBLE, 0);
            se.value = make(se.group, "value", se.type, se.cols);
            if (f == "label_axial" || f == "label_radial")
                str_attr(se.value, "meaning",
                         fmt::format("1 red, 0 blue, -1 not labelled (before t = {} s or inserted "
                                     "later); {}",
                                     label_time_,
                                     f == "label_axial"
                                         ? "red below the axial split (" +
                                               (from_columns_ ? std::string("mixing_labels")
                                                              : label_split_) +
                                               ")"
                                         : std::string("red outside the mass-median radius")));
            const char* unit = f == "position" || f == "radius" ? "m"
                               : f == "velocity"                ? "m s-1"
                               : f == "angular_velocity"        ? "rad s-1"
                               : f == "force"                   ? "N"
                                                                : "";
            if (*unit) str_attr(se.value, "unit", unit);
            str_attr(se.time, "unit", "s");
            series_.emplace_back(f, se);
            layout_.emplace_back(f, se.cols);
        }
    }
    /// The surface triangles of each geometry that has a mesh, and their vertices per frame.
    void open_geometry_series(const SceneView& view) {
        const auto& G = view.geometries();
        for (std::size_t k = 0; k < G.size(); ++k) {
            mesh_.clear();
            if (!G[k]->surface_mesh(mesh_) || mesh_.vertices.empty()) continue;
            GeoSeries gs;
            gs.index = k;
            gs.name = view.geometry_names()[k];
            gs.vertices = mesh_.vertices.size();
            gs.triangles = mesh_.triangles.size();
            if (H5Lexists(file_id_, "/geometry", H5P_DEFAULT) <= 0)
                H5Gclose(H5Gcreate2(file_id_, "/geometry", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
            const std::string gp = "/geometry/" + gs.name;
            hid_t g = H5Gcreate2(file_id_, gp.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            {
                hsize_t d[2] = {gs.triangles, 3};
                hid_t sp = H5Screate_simple(2, d, nullptr);
                hid_t ds = H5Dcreate2(g, "triangles", H5T_NATIVE_INT32, sp, H5P_DEFAULT,
                                      H5P_DEFAULT, H5P_DEFAULT);
                H5Dwrite(ds, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                         mesh_.triangles.data());
                str_attr(ds, "meaning", "vertex indices (0-based) of each surface triangle");
                H5Dclose(ds);
                H5Sclose(sp);
            }
            str_attr(g, "model", "surface triangles for pictures (contacts use the exact shape)");
            gs.se.cols = 3;
            gs.se.type = H5T_NATIVE_DOUBLE;
            gs.se.group = H5Gcreate2(g, "vertices", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            H5Gclose(g);
            gs.se.step = make(gs.se.group, "step", H5T_NATIVE_INT64, 0);
            gs.se.time = make(gs.se.group, "time", H5T_NATIVE_DOUBLE, 0);
            gs.se.value = make(gs.se.group, "value", H5T_NATIVE_DOUBLE, 3, gs.vertices);
            str_attr(gs.se.value, "unit", "m");
            geo_.push_back(gs);
        }
    }
    /// Extendible dataset: [frames] for step/time, [frames, rows(, 3)] for value.
    hid_t make(hid_t g, const char* name, hid_t type, int cols, std::size_t rows = 0) {
        if (rows == 0) rows = rows_;
        const int rank = cols == 0 ? 1 : cols == 1 ? 2 : 3;
        hsize_t dims[3] = {0, rows, 3}, maxd[3] = {H5S_UNLIMITED, rows, 3},
                chunk[3] = {cols == 0 ? 256u : 1u, std::max<hsize_t>(rows, 1), 3};
        hid_t sp = H5Screate_simple(rank, dims, maxd);
        hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
        H5Pset_chunk(pl, rank, chunk);
        if (level_ > 0 && cols > 0) {
            H5Pset_shuffle(pl);
            H5Pset_deflate(pl, static_cast<unsigned>(level_));
        }
        hid_t ds = H5Dcreate2(g, name, type, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
        H5Pclose(pl);
        H5Sclose(sp);
        if (ds < 0)
            throw RuntimeError(fmt::format("{}: cannot create '{}' in '{}'", where_, name, tmp_));
        return ds;
    }
    void append(Series& se, std::int64_t step, Real t, const void* data, std::size_t rows = 0) {
        if (rows == 0) rows = rows_;
        const hsize_t k = se.frames;
        auto grow = [&](hid_t ds, int rank, const void* src, hid_t type) {
            hsize_t dims[3] = {k + 1, rows, 3}, start[3] = {k, 0, 0}, count[3] = {1, rows, 3};
            if (H5Dset_extent(ds, dims) < 0) return false;
            hid_t fs = H5Dget_space(ds);
            H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
            hid_t ms = H5Screate_simple(rank, count, nullptr);
            const herr_t e = H5Dwrite(ds, type, ms, fs, H5P_DEFAULT, src);
            H5Sclose(ms);
            H5Sclose(fs);
            return e >= 0;
        };
        const bool ok = grow(se.step, 1, &step, H5T_NATIVE_INT64) &&
                        grow(se.time, 1, &t, H5T_NATIVE_DOUBLE) &&
                        grow(se.value, se.cols == 1 ? 2 : 3, data, se.type);
        if (!ok)
            throw RuntimeError(
                fmt::format("{}: cannot write frame {} to '{}' (disk full?)", where_, k, tmp_));
        ++se.frames;
    }
    void close() {
        for (auto& [n, se] : series_) {
            H5Dclose(se.step);
            H5Dclose(se.time);
            H5Dclose(se.value);
            H5Gclose(se.group);
        }
        series_.clear();
        for (auto& gs : geo_) { // the list stays: the XDMF of a finished file needs it
            if (gs.se.group < 0) continue;
            H5Dclose(gs.se.step);
            H5Dclose(gs.se.time);
            H5Dclose(gs.se.value);
            H5Gclose(gs.se.group);
            gs.se.group = gs.se.step = gs.se.time = gs.se.value = -1;
        }
        if (mass_ds_ >= 0) H5Dclose(mass_ds_);
        mass_ds_ = -1;
        if (pgroup_ >= 0) H5Gclose(pgroup_);
        pgroup_ = -1;
        if (file_id_ >= 0) H5Fclose(file_id_);
        file_id_ = -1;
    }
    /// XDMF 3 temporal collection: one Polyvertex grid per frame, hyperslabs into the HDF5 file.
    void write_xdmf(const std::string& h5, const std::filesystem::path& out) const {
        const std::string h5name = std::filesystem::path(h5).filename().string();
        const std::size_t F = times_.size();
        std::string x =
            "<?xml version=\"1.0\" ?>\n<!-- written by gmix h5md_writer; open in "
            "ParaView with the \"XDMF Reader\" (not Xdmf3) -->\n<Xdmf Version=\"3.0\">\n<Domain>\n"
            "<Grid Name=\"particles\" GridType=\"Collection\" "
            "CollectionType=\"Temporal\">\n";
        auto slab = [&](std::size_t k, const std::string& path, std::size_t rows, int cols,
                        const char* nt, int prec) {
            const std::string d = cols == 3 ? fmt::format("{} 3", rows) : fmt::format("{}", rows);
            const std::string full =
                cols == 3 ? fmt::format("{} {} 3", F, rows) : fmt::format("{} {}", F, rows);
            const int rank = cols == 3 ? 3 : 2;
            std::string sel = rank == 3 ? fmt::format("{} 0 0 1 1 1 1 {} 3", k, rows)
                                        : fmt::format("{} 0 1 1 1 {}", k, rows);
            return fmt::format("<DataItem ItemType=\"HyperSlab\" Dimensions=\"{}\">\n"
                               "<DataItem Dimensions=\"3 {}\" Format=\"XML\">{}</DataItem>\n"
                               "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
                               "Format=\"HDF\">{}:{}</DataItem>\n</DataItem>\n",
                               d, rank, sel, full, nt, prec, h5name, path);
        };
        auto field = [&](const std::string& name) {
            return fmt::format("/particles/{}/{}/value", group_, name);
        };
        const bool multi = !geo_.empty(); // particles and surfaces: one spatial collection
        for (std::size_t k = 0; k < F; ++k) {
            const std::string time = fmt::format("<Time Value=\"{:.9g}\"/>\n", times_[k]);
            if (multi)
                x += fmt::format("<Grid Name=\"frame{}\" GridType=\"Collection\" "
                                 "CollectionType=\"Spatial\">\n{}"
                                 "<Grid Name=\"particles\" GridType=\"Uniform\">\n",
                                 k, time);
            else
                x += fmt::format("<Grid Name=\"frame{}\" GridType=\"Uniform\">\n{}", k, time);
            x += fmt::format("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n"
                             "<Geometry GeometryType=\"XYZ\">\n{}</Geometry>\n",
                             rows_, slab(k, field("position"), rows_, 3, "Float", 8));
            for (const auto& [name, cols] : layout_) {
                if (name == "position") continue;
                const bool vec = cols == 3, integer = is_int_field(name);
                x += fmt::format("<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n{}"
                                 "</Attribute>\n",
                                 name, vec ? "Vector" : "Scalar",
                                 slab(k, field(name), rows_, cols, integer ? "Int" : "Float", 8));
            }
            x += "</Grid>\n";
            if (!multi) continue;
            for (const auto& gs : geo_) {
                const std::string gp = "/geometry/" + gs.name;
                x += fmt::format("<Grid Name=\"{}\" GridType=\"Uniform\">\n"
                                 "<Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n"
                                 "<DataItem Dimensions=\"{} 3\" NumberType=\"Int\" Precision=\"4\" "
                                 "Format=\"HDF\">{}:{}/triangles</DataItem>\n</Topology>\n"
                                 "<Geometry GeometryType=\"XYZ\">\n{}</Geometry>\n</Grid>\n",
                                 gs.name, gs.triangles, gs.triangles, h5name, gp,
                                 slab(k, gp + "/vertices/value", gs.vertices, 3, "Float", 8));
            }
            x += "</Grid>\n";
        }
        x += "</Grid>\n</Domain>\n</Xdmf>\n";
        const std::string tmp = out.string() + ".tmp";
        {
            std::ofstream f(tmp);
            f << x;
            if (!f) throw RuntimeError(fmt::format("{}: cannot write '{}'", where_, tmp));
        }
        std::filesystem::rename(tmp, out);
    }

    Schedule sched_;
    std::string file_, subset_, group_, where_, path_, tmp_;
    std::vector<std::string> fields_;
    Real d_large_ = NAN;
    int level_ = 4;
    bool xdmf_ = true, rotation_ = false;
    std::size_t rows_ = 0, next_row_ = 0;
    hid_t file_id_ = -1, pgroup_ = -1;
    std::vector<std::pair<std::string, Series>> series_;
    std::vector<std::pair<std::string, int>> layout_; // field and columns, for the XDMF
    std::vector<std::int64_t> row_of_;                // id -> row; -1 not in the subset, -2 unseen
    std::vector<std::int64_t> fresh_, ibuf_, steps_;
    std::vector<Real> buf_, times_;
    // labels
    LabelTime label_time_key_;
    bool own_label_keys_ = false, from_columns_ = false;
    Real label_time_ = 0, label_value_ = NAN;
    std::string label_axis_ = "z", label_split_ = "midplane";
    std::vector<Real> label_range_;
    bool labelled_ = false;
    std::vector<std::int8_t> axial_, radial_;
    // geometry surfaces
    struct GeoSeries {
        std::size_t index = 0, vertices = 0, triangles = 0;
        std::string name;
        Series se;
    };
    bool geometry_ = true;
    std::vector<GeoSeries> geo_;
    Mesh mesh_;
    // time-independent data and run parameters
    hid_t mass_ds_ = -1;
    std::vector<Real> mass_rows_, species_density_;
    std::string species_names_;
    Real dt_ = 0;
};
} // namespace

GMIX_PLUGIN("h5md", "0.2.0",
            GMIX_OBSERVER(H5mdWriter, "h5md_writer",
                          "particle trajectories in H5MD (HDF5) with an XDMF sidecar for "
                          "ParaView"),
            GMIX_READER(gmix::h5md::H5mdReader, "h5md",
                        "reads the trajectories h5md_writer writes (gmix analyze)"))
