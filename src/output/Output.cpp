#include "output/Output.h"

#include "core/Error.h"
#include "output/AtomicFile.h"

#include <cerrno>
#include <cstring>

namespace granula {

Output::Output() = default;
namespace {
std::string reason(int error) {
    return error != 0 ? std::strerror(error) : "unknown input/output error";
}
} // namespace

Output::~Output() {
    try {
        flush();
    } catch (const std::exception&) { // main() flushes and reports before; nothing to tell here
    }
}

void Output::set_screen(const std::string& target) {
    if (target == "none") {
        screen_file_.reset();
        screen_ = nullptr;
        return;
    }
    auto file = std::make_unique<std::ofstream>(target);
    if (!*file) throw InputError("Cannot open screen file '" + target + "'");
    screen_file_ = std::move(file);
    screen_ = screen_file_.get();
    screen_name_ = "file '" + target + "'";
}

void Output::set_log(const std::string& path, bool append) {
    if (log_) {
        errno = 0;
        if (!log_->flush()) throw RunError(lose_log(errno));
    }
    log_.reset();
    if (path == "none") return;
    if (const std::string error = make_parent_directories(path); !error.empty())
        throw InputError("Cannot open logfile '" + path + "': " + error);
    auto file = std::make_unique<std::ofstream>(path, append ? std::ios::app : std::ios::trunc);
    if (!*file) throw InputError("Cannot open logfile '" + path + "': " + std::strerror(errno));
    log_ = std::move(file);
    log_name_ = path;
}

void Output::screen(const std::string& text) {
    if (!screen_) return;
    errno = 0;
    if (!(*screen_ << text)) throw RunError(lose_screen(errno));
}

void Output::log(const std::string& text) {
    if (!log_) return;
    errno = 0;
    if (!(*log_ << text)) throw RunError(lose_log(errno));
}

void Output::flush() {
    std::string error;
    errno = 0;
    if (screen_ && !screen_->flush()) error = lose_screen(errno);
    errno = 0;
    if (log_ && !log_->flush()) {
        std::string log_error = lose_log(errno);
        if (error.empty()) error = std::move(log_error);
    }
    if (!error.empty()) throw RunError(error);
}

std::string Output::lose_screen(int error) {
    std::string message =
        "Cannot write the screen output to " + screen_name_ + ": " + reason(error);
    screen_ = nullptr;
    screen_file_.reset();
    screen_lost_ = true;
    return message;
}

std::string Output::lose_log(int error) {
    std::string message = "Cannot write logfile '" + log_name_ + "': " + reason(error);
    log_.reset(); // its destructor's flush fails again, silently
    return message;
}

} // namespace granula
