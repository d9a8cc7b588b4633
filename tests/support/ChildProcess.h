#pragma once
// The real granula binary as a child process, for tests of what only a process shows: exit
// status, signals, files left behind.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace granula::test {

/// Writes `deck` to dir/deck.in and starts the binary on it in `dir` (log in dir/log.txt, screen
/// output in dir/stdout.txt and dir/stderr.txt); returns its pid.
inline pid_t start_granula(const std::filesystem::path& dir, const std::string& deck) {
    std::ofstream(dir / "deck.in") << deck;
    const pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir.c_str()) != 0) _exit(126);
        if (!freopen("stdout.txt", "w", stdout) || !freopen("stderr.txt", "w", stderr)) _exit(126);
        execl(GRANULA_BINARY, "granula", "-in", "deck.in", "-log", "log.txt", "-screen", "none",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    return pid;
}

/// Waits until `file` exists (a child's first checkpoint, say); false after `seconds`.
inline bool wait_for_file(const std::filesystem::path& file, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!std::filesystem::exists(file) && std::chrono::steady_clock::now() < end)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return std::filesystem::exists(file);
}

/// A file's whole text ("" when it cannot be read): a child's log, for failure messages.
inline std::string read_text(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// The child's wait status, or -1 (after killing it) when it has not ended within `seconds`:
/// a hung child fails the test instead of hanging the suite.
inline int wait_status(pid_t pid, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
        if (waitpid(pid, &status, WNOHANG) == pid) return status;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
}

} // namespace granula::test
