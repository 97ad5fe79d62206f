// progress: a progress bar with simulated time, steps/s and ETA on a terminal; one plain line
// every few seconds when stderr is not a terminal.
#include <gmix/plugin/plugin.hpp>
#include <gmix/scene/scene.hpp>

#include <fmt/format.h>

#include <cstdio>
#include <deque>
#include <unistd.h>

namespace {
using namespace gmix;

class Progress final : public Observer {
public:
    /// Over every particle on the first process of a distributed run.
    Distribution distribution() const override { return Distribution::gathered; }
    explicit Progress(Params& p) : sched_(parse_schedule(p, 50)) {
        tty_interval_ = p.get<Real>("tty_interval", 0.25, gt(0), "terminal refresh (wall s)");
        log_interval_ = p.get<Real>("log_interval", 5.0, gt(0),
                                    "plain line interval when stderr is not a terminal (wall s)");
        window_ = p.get<Real>("eta_window", 30.0, gt(0),
                              "steps/s and ETA over the last this many wall seconds (the cost "
                              "of a step changes as a bed fills)");
        tty_ = isatty(fileno(stderr)) == 1;
        sched_.at_start = false;
    }
    Schedule schedule() const override { return sched_; }
    void sample(const SceneView&, const StepInfo& i) override {
        const bool end = i.step >= i.total_steps;
        // (wall, step) of the recent samples: the rate over the last window_ wall seconds
        if (recent_.empty()) recent_.push_back({0.0, i.first_step});
        recent_.push_back({i.wall_seconds, i.step});
        while (recent_.size() > 2 && recent_[1].first < i.wall_seconds - window_)
            recent_.pop_front();
        if (!end && i.wall_seconds - last_ < (tty_ ? tty_interval_ : log_interval_)) return;
        last_ = i.wall_seconds;
        const double frac =
            i.total_steps ? static_cast<double>(i.step) / static_cast<double>(i.total_steps) : 1.0;
        const double dw = i.wall_seconds - recent_.front().first;
        const double rate = dw > 0 ? static_cast<double>(i.step - recent_.front().second) / dw : 0;
        const double eta = rate > 0 ? static_cast<double>(i.total_steps - i.step) / rate : 0;
        if (tty_) {
            const int w = 30;
            const int fill = static_cast<int>(frac * w);
            fmt::print(stderr,
                       "\r[{}{}] {:5.1f}%  t = {:.4g} / {:.4g} s  {:.0f} steps/s  ETA {:.0f} s   ",
                       std::string(static_cast<std::size_t>(fill), '#'),
                       std::string(static_cast<std::size_t>(w - fill), '.'), 100 * frac, i.t,
                       i.t_end, rate, eta);
            if (end) fmt::print(stderr, "\n");
        } else {
            fmt::print(stderr,
                       "progress: {:5.1f}%  step {} / {}  t = {:.4g} / {:.4g} s  {:.0f} steps/s  "
                       "ETA {:.0f} s\n",
                       100 * frac, i.step, i.total_steps, i.t, i.t_end, rate, eta);
        }
        std::fflush(stderr);
    }
    void finish(ResultSink&) override {}

    /// Only the terminal line; nothing to carry over a restart.
    bool checkpointable() const override { return true; }

private:
    Schedule sched_;
    Real tty_interval_ = 0.25, log_interval_ = 5, window_ = 30;
    std::deque<std::pair<double, std::int64_t>> recent_;
    bool tty_ = false;
    double last_ = -1e300;
};
} // namespace

GMIX_PLUGIN("progress", "0.1.0",
            GMIX_OBSERVER(Progress, "progress",
                          "progress bar (terminal) or periodic progress lines (logs)"))
