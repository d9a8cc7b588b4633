#include "restart/Signals.h"

#include <csignal>

namespace granula::signals {

namespace {
volatile std::sig_atomic_t received = 0;

extern "C" void record_stop(int signal) {
    received = signal;
}
} // namespace

void install_stop_handlers() {
    struct sigaction action {};
    action.sa_handler = record_stop;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART; // reads and writes in progress complete
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

int pending_stop() {
    return received;
}

void clear_stop() {
    received = 0;
}

const char* name(int signal) {
    switch (signal) {
    case SIGINT:
        return "SIGINT";
    case SIGTERM:
        return "SIGTERM";
    default:
        return "a signal";
    }
}

} // namespace granula::signals
