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

    void screen(const std::string& text);
    void log(const std::string& text);
    void both(const std::string& text) {
        screen(text);
        log(text);
    }
    /// A warning, as LAMMPS prints it ("WARNING: ...") on screen and in the log.
    void warning(const std::string& text) { both("WARNING: " + text + "\n"); }
    void flush();

private:
    std::ostream* screen_ = &std::cout;
    std::unique_ptr<std::ofstream> screen_file_;
    std::unique_ptr<std::ofstream> log_;
};

} // namespace granula
