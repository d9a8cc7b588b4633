#include "run/Progress.h"

#include "output/Output.h"

#include <fmt/format.h>

namespace granula {

void Progress::start(long long first, long long last) {
    first_ = first;
    last_ = last;
    start_ = last_print_ = Clock::now();
}

double Progress::elapsed() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

void Progress::update(long long step, Output& out) {
    if ((step & 63) != 0) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_print_).count() < interval_seconds) return;
    last_print_ = now;
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const double done = static_cast<double>(step - first_);
    const double total = static_cast<double>(last_ - first_);
    const double rate = seconds > 0 ? done / seconds : 0.0;
    const double left = rate > 0 ? (total - done) / rate : 0.0;
    out.screen(fmt::format("  progress: {:5.1f}%  step {} of {}  {:.0f} steps/s  {} left\n",
                           total > 0 ? 100.0 * done / total : 100.0, step, last_, rate,
                           format_duration(left)));
    out.flush();
}

std::string format_duration(double seconds) {
    if (!(seconds >= 0) || seconds > 3.6e8) return "--:--:--";
    const long long s = static_cast<long long>(seconds + 0.5);
    return fmt::format("{}:{:02d}:{:02d}", s / 3600, (s / 60) % 60, s % 60);
}

} // namespace granula
