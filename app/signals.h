#pragma once
// Signals a user or the system sends during a run. SIGINT and SIGTERM stop the run at once
// with a one-line message and exit 130 / 143 (128 + the signal, the shell's convention),
// after removing any named temporary output (image/atomic_file.h; with O_TMPFILE there is
// normally none). SIGXFSZ (`ulimit -f`) is ignored, so a write past the limit fails with
// EFBIG and the writer's message names the file, instead of the process dying silently.

namespace tripla::app {

void install_signal_handlers();

}  // namespace tripla::app
