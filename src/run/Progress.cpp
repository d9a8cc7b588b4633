#include "run/Progress.h"

#include "api/Style.h"
#include "output/Output.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granula {

void HaltEstimate::reset(double start, double target) {
    samples_.clear();
    start_ = start;
    target_ = target;
}

void HaltEstimate::add(double seconds, double value) {
    if (samples_.empty()) first_seconds_ = seconds;
    samples_.push_back({seconds, value});
    const double window =
        std::clamp(0.5 * (seconds - first_seconds_), min_window, std::max(min_window, max_window));
    while (samples_.size() > 2 && samples_.front().seconds < seconds - window) samples_.pop_front();
}

double HaltEstimate::fraction() const {
    const double span = target_ - start_;
    if (span == 0.0) return 1.0;
    const double f = (value() - start_) / span;
    return std::isfinite(f) ? std::clamp(f, 0.0, 1.0) : 0.0;
}

std::optional<double> HaltEstimate::seconds_left() const {
    const std::size_t n = samples_.size();
    if (n < 4) return std::nullopt;
    // Least squares value = a + b (t - tm), about the means for accuracy.
    double tm = 0.0, vm = 0.0;
    for (const Sample& s : samples_) {
        tm += s.seconds;
        vm += s.value;
    }
    tm /= static_cast<double>(n);
    vm /= static_cast<double>(n);
    double stt = 0.0, stv = 0.0;
    for (const Sample& s : samples_) {
        stt += (s.seconds - tm) * (s.seconds - tm);
        stv += (s.seconds - tm) * (s.value - vm);
    }
    if (!(stt > 0.0)) return std::nullopt;
    const double slope = stv / stt;
    double ssr = 0.0;
    for (const Sample& s : samples_) {
        const double r = s.value - vm - slope * (s.seconds - tm);
        ssr += r * r;
    }
    const double error = std::sqrt(ssr / static_cast<double>(n - 2) / stt);
    // Toward the target: from the start value's side (a check past the target ends the run).
    const double dir = target_ >= start_ ? 1.0 : -1.0;
    const double rate = dir * slope;
    if (!(rate > 0.0) || !(rate > significance * error)) return std::nullopt;
    const double now = samples_.back().seconds;
    const double distance = dir * (target_ - (vm + slope * (now - tm))); // from the fit now
    const double left = std::max(0.0, distance / rate);
    return std::isfinite(left) ? std::optional<double>(left) : std::nullopt;
}

void Progress::start(long long first, long long last, const HaltReport* halt) {
    first_ = first;
    last_ = last;
    halt_ = halt;
    sampled_step_ = -1;
    sampled_seconds_ = -1e300;
    if (halt_) estimate_.reset(0.0, halt_->target);
    start_ = last_print_ = Clock::now();
}

double Progress::elapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

void Progress::update(long long step, Output& out) {
    if ((step & 63) != 0) return;
    const auto now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - start_).count();
    // A new check of the halt attribute in this run: a sample of its approach.
    if (halt_ && halt_->ordered && halt_->step > first_ && halt_->step != sampled_step_ &&
        seconds - sampled_seconds_ >= sample_seconds) {
        if (sampled_step_ < 0) estimate_.reset(halt_->start, halt_->target);
        estimate_.add(seconds, halt_->value);
        sampled_step_ = halt_->step;
        sampled_seconds_ = seconds;
    }
    if (std::chrono::duration<double>(now - last_print_).count() < interval_seconds) return;
    last_print_ = now;
    const double done = static_cast<double>(step - first_);
    const double rate = seconds > 0 ? done / seconds : 0.0;
    if (halt_) {
        out.screen(halt_line(step, seconds, rate));
    } else {
        const double total = static_cast<double>(last_ - first_);
        const double left = rate > 0 ? (total - done) / rate : 0.0;
        out.screen(fmt::format("  progress: {:5.1f}%  step {} of {}  {:.0f} steps/s  {} left\n",
                               total > 0 ? 100.0 * done / total : 100.0, step, last_, rate,
                               format_duration(left)));
    }
    out.flush();
}

std::string Progress::halt_line(long long step, double seconds, double rate) const {
    const std::string tail =
        fmt::format("step {}  {:.0f} steps/s  {} elapsed", step, rate, format_duration(seconds));
    if (!halt_->ordered)
        return fmt::format("  progress: {}  (halt when {} {} {})\n", tail, halt_->name, halt_->op,
                           halt_->target);
    if (estimate_.empty())
        return fmt::format("  progress: {} not checked yet (target {:.2e})  {}\n", halt_->name,
                           halt_->target, tail);
    const auto left = estimate_.seconds_left();
    return fmt::format("  progress: {} {:.2e} of {:.2e} ({}%)  {}  {}\n", halt_->name,
                       estimate_.value(), halt_->target,
                       static_cast<int>(std::floor(100.0 * estimate_.fraction())), tail,
                       left ? format_duration(*left) + " left" : std::string("time left unknown"));
}

std::string format_duration(double seconds) {
    if (!(seconds >= 0) || seconds > 3.6e8) return "--:--:--";
    const long long s = static_cast<long long>(seconds + 0.5);
    return fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
}

} // namespace granula
