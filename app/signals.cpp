#include "signals.h"

#include <unistd.h>

#include <csignal>
#include <cstring>

#include "image/atomic_file.h"

namespace tripla::app {

namespace {

// Async-signal-safe: write(2), unlink(2) (inside remove_temporaries_on_signal), _exit(2).
extern "C" void stop_on_signal(int signal) {
    remove_temporaries_on_signal();
    const char* text = signal == SIGINT ? "\ntripla: interrupted (SIGINT); unfinished outputs discarded\n"
                                        : "\ntripla: terminated (SIGTERM); unfinished outputs discarded\n";
    const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
    (void)ignored;  // nothing else can be done about a failed message
    ::_exit(128 + signal);
}

}  // namespace

void install_signal_handlers() {
    struct sigaction action {};
    action.sa_handler = stop_on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    std::signal(SIGXFSZ, SIG_IGN);
}

}  // namespace tripla::app
