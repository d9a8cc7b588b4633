#pragma once
// The progress line of a long run on the screen, printed at most every few seconds, checked
// cheaply (a clock read every 64 steps). Without a fix halt: percentage of the run's steps,
// steps per second, time left. With one whose operator orders (< <= > >=): the attribute's
// distance to its target and the time left from the rate it approaches it (HaltEstimate); with
// == != |^: the steps and elapsed time only. The attribute is read from the fix's last check
// (HaltReport), never evaluated here.
#include <chrono>
#include <deque>
#include <optional>
#include <string>

namespace granula {

class Output;
struct HaltReport;

/// Progress of an attribute toward a target from samples (wall seconds, value): the fraction of
/// the way from the start value, and the time left from a least-squares line through the samples
/// of the last stretch of wall time (half the time since the first sample, between min_window
/// and max_window seconds). The time left is unknown unless that line approaches the target
/// clearly: its slope more than `significance` standard errors away from zero, toward the target
/// (a noisy attribute that stalls or moves away gives no number rather than a wrong one).
class HaltEstimate {
public:
    void reset(double start, double target);
    void add(double seconds, double value);
    bool empty() const { return samples_.empty(); }
    double value() const { return samples_.empty() ? start_ : samples_.back().value; }
    /// The fraction of the way from start to target of the last value, in [0, 1].
    double fraction() const;
    /// Seconds from the last sample until the target, nullopt when unknown.
    std::optional<double> seconds_left() const;

    double min_window = 20.0, max_window = 600.0, significance = 3.0;

private:
    struct Sample {
        double seconds, value;
    };
    std::deque<Sample> samples_;
    double start_ = 0.0, target_ = 0.0, first_seconds_ = 0.0;
};

class Progress {
public:
    /// `halt`: the first fix halt's report of its ordering condition, else of any condition,
    /// else nullptr (the line then shows the run's steps). It must outlive the run.
    void start(long long first, long long last, const HaltReport* halt = nullptr);
    /// Called after each step; prints when the interval has passed.
    void update(long long step, Output& out);
    double elapsed() const;
    double interval_seconds = 5.0;
    /// Least wall time between two samples of the halt attribute (bounds the samples kept).
    double sample_seconds = 0.25;

private:
    using Clock = std::chrono::steady_clock;
    std::string halt_line(long long step, double seconds, double rate) const;
    Clock::time_point start_, last_print_;
    long long first_ = 0, last_ = 0;
    const HaltReport* halt_ = nullptr;
    HaltEstimate estimate_;
    long long sampled_step_ = -1;
    double sampled_seconds_ = -1e300;
};

std::string format_duration(double seconds); ///< H:MM:SS

} // namespace granula
