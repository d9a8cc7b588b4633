#include "output/Output.h"

#include "core/Error.h"
#include "output/AtomicFile.h"

#include <cerrno>
#include <cstring>

namespace granula {

Output::Output() = default;
Output::~Output() {
    flush();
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
}

void Output::set_log(const std::string& path, bool append) {
    if (log_) log_->flush();
    log_.reset();
    if (path == "none") return;
    if (const std::string error = make_parent_directories(path); !error.empty())
        throw InputError("Cannot open logfile '" + path + "': " + error);
    auto file = std::make_unique<std::ofstream>(path, append ? std::ios::app : std::ios::trunc);
    if (!*file) throw InputError("Cannot open logfile '" + path + "': " + std::strerror(errno));
    log_ = std::move(file);
}

void Output::screen(const std::string& text) {
    if (screen_) *screen_ << text;
}

void Output::log(const std::string& text) {
    if (log_) *log_ << text;
}

void Output::flush() {
    if (screen_) screen_->flush();
    if (log_) log_->flush();
}

} // namespace granula
