#pragma once
// The progress line of a long run on the screen: percentage, steps per second, time left.
// Checked cheaply (a clock read every 64 steps), printed at most every few seconds.
#include <chrono>
#include <string>

namespace granula {

class Output;

class Progress {
public:
    void start(long long first, long long last);
    /// Called after each step; prints when the interval has passed.
    void update(long long step, Output& out);
    double elapsed() const;
    double interval_seconds = 5.0;

private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point start_, last_print_;
    long long first_ = 0, last_ = 0;
};

std::string format_duration(double seconds); ///< H:MM:SS

} // namespace granula
