// mixing_labels: the red/blue mixing labels (gmix/analysis/labels.hpp) as two integer particle
// columns, set once at the labelling time for every observer that reads them (lacey's
// label_source column, the trajectory's labels): label_axial (1 red below the axial split, 0
// blue) and label_radial (1 red outside the mass-median distance from the axis). A
// gmix::Labeller: the kernel samples it before the other observers, and its time is the
// default t_label of the observers that measure from the labelling time. Before the labelling,
// and for particles created after it, both columns hold -1.
#include <gmix/analysis/labels.hpp>
#include <gmix/io/result_sink.hpp>
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <cmath>

namespace {
using namespace gmix;

class MixingLabels final : public CheckpointFields<MixingLabels, Labeller> {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit MixingLabels(Params& p) : sched_(parse_schedule(p, 1)) {
        time_ = p.get<Real>("time", ge(0),
                            "labelling time t_L (s): the labels are set at the first sample at "
                            "or after it; the default t_label of the other observers");
        axis_ = p.choice("axis", "z", {"x", "y", "z"}, "the vessel axis");
        split_ = p.word_or_real("split", "midplane", {"midplane", "mass_median"}, value_, any(),
                                "label_axial: 'midplane' (of split_range), 'mass_median', or a "
                                "coordinate along the axis (m)");
        range_ = p.get<std::vector<Real>>("split_range", {0.0, 0.15}, any(),
                                          "midplane: [z_min, z_max] of the vessel (m)");
        if (p.describing()) return;
        if (range_.size() != 2 || !(range_[0] < range_[1]))
            p.fail_key("split_range", "expected [z_min, z_max] in m with z_min < z_max");
        if (split_.empty() && (value_ <= range_[0] || value_ >= range_[1]))
            p.fail_key("split", fmt::format("split = {} m lies outside split_range [{}, {}] m: "
                                            "every particle would get one label",
                                            value_, range_[0], range_[1]));
        sched_.from = time_;
        sched_.from_key = "time";
        sched_.at_end = false;
    }
    Schedule schedule() const override { return sched_; }
    Real label_time() const override { return time_; }
    std::vector<std::string> label_columns() const override {
        return {"label_axial", "label_radial"};
    }
    void declare(Requirements& r) const override {
        r.add_column("label_axial", ColumnType::integer, -1); // -1: not labelled (yet)
        r.add_column("label_radial", ColumnType::integer, -1);
    }
    void bind(const BindContext& ctx) override { P_ = ctx.particles; }
    void sample(const SceneView& s, const StepInfo& info) override {
        if (labelled_ || info.t + 1e-12 < time_) return;
        const ParticleStore& P = s.particles();
        const int ax = axis_ == "x" ? 0 : axis_ == "y" ? 1 : 2;
        const labels::SplitLabels a = labels::split(P, true, ax, split_.empty() ? "value" : split_,
                                                    value_, range_[0], range_[1]);
        const labels::SplitLabels r = labels::split(P, false, ax, "mass_median", 0, 0, 0);
        ExtraColumn* ca = P_->column("label_axial");
        ExtraColumn* cr = P_->column("label_radial");
        for (std::size_t i = 0; i < P.size(); ++i) {
            const auto id = static_cast<std::size_t>(P.id[i]);
            ca->integer[i] = a.by_id[id];
            cr->integer[i] = r.by_id[id];
        }
        labelled_ = true;
        at_ = info.t;
        axial_split_ = a.split;
        radial_split_ = r.split;
        axial_f_ = a.red_fraction;
        radial_f_ = r.red_fraction;
    }
    void finish(ResultSink& out) override {
        out.attr("", "time", time_);
        out.attr("", "axis", axis_);
        out.attr("", "split", split_.empty() ? fmt::format("{:g} m", value_) : split_);
        out.attr("", "labelled", static_cast<Real>(labelled_ ? 1 : 0));
        out.attr("", "labelled_at", labelled_ ? at_ : NAN);
        out.attr("", "axial_split", axial_split_);
        out.attr("", "axial_red_mass_fraction", axial_f_);
        out.attr("", "radial_split", radial_split_);
        out.attr("", "radial_red_mass_fraction", radial_f_);
        out.attr("", "units",
                 std::string("time, labelled_at: s; axial_split: m along the axis; radial_split: "
                             "m from the axis; fractions: -"));
    }

    template <class S, class IO>
    static void state_fields(S& s, IO& io) {
        io("labelled", s.labelled_);
        io("at", s.at_);
        io("axial_split", s.axial_split_);
        io("radial_split", s.radial_split_);
        io("axial_f", s.axial_f_);
        io("radial_f", s.radial_f_);
    }

private:
    Schedule sched_;
    Real time_ = 0, value_ = NAN;
    std::string axis_ = "z", split_ = "midplane";
    std::vector<Real> range_;
    ParticleStore* P_ = nullptr;
    bool labelled_ = false;
    Real at_ = NAN, axial_split_ = NAN, radial_split_ = NAN, axial_f_ = NAN, radial_f_ = NAN;
};

} // namespace

GMIX_PLUGIN("mixing_labels", "0.1.0",
            GMIX_OBSERVER(MixingLabels, "mixing_labels",
                          "red/blue mixing labels (axial and radial split) as particle columns, "
                          "set once at the labelling time for the other observers"))
