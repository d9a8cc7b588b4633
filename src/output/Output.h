#pragma once
// Where text goes: the screen (stdout or a file, or nowhere) and the log file, as LAMMPS's
// -screen and -log flags and the log command set them. Owned by the interpreter, shared with the
// simulation; it survives `clear`.
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

namespace granula {

class Output {
public:
    Output();
    ~Output();
    Output(const Output&) = delete;
    Output& operator=(const Output&) = delete;

    /// "none" silences the screen; any other name writes the screen text to that file.
    void set_screen(const std::string& target);
    /// Opens (or appends to) a log file; "none" closes it.
    void set_log(const std::string& path, bool append = false);
    bool has_log() const { return log_ != nullptr; }

    /// Text written to a stream that fails (a full disk, a closed pipe) throws a RunError naming
    /// the stream and the system's reason; that stream is then closed, so that the error itself
    /// still reaches the other one.
    void screen(const std::string& text);
    void log(const std::string& text);
    void both(const std::string& text) {
        screen(text);
        log(text);
    }
    /// A warning, as LAMMPS prints it ("WARNING: ...") on screen and in the log.
    void warning(const std::string& text) { both("WARNING: " + text + "\n"); }
    /// Pushes buffered text out; throws as screen() and log() do when a stream fails.
    void flush();
    /// True once the screen failed: an error report must then go to standard error.
    bool screen_lost() const { return screen_lost_; }

private:
    std::string lose_screen(int error);
    std::string lose_log(int error);

    std::ostream* screen_ = &std::cout;
    std::unique_ptr<std::ofstream> screen_file_;
    std::unique_ptr<std::ofstream> log_;
    std::string screen_name_ = "standard output", log_name_;
    bool screen_lost_ = false;
};

} // namespace granula
