// SIGINT and SIGTERM for the long-running subcommands (run, paper, study): the first signal
// only sets a flag, which the work loops poll to stop cleanly and write what they have as
// explicitly partial files; a second one (SIGINT or SIGTERM, 0.5 s or more after the first:
// sooner it is the same request sent twice, as by GNU timeout) kills the process at once.
#pragma once

namespace rovsmc::cli {

/// Installs the handlers for SIGINT and SIGTERM. Idempotent.
void install_interrupt_handlers();

/// True once SIGINT or SIGTERM has arrived. Cheap (one relaxed atomic load): poll it freely.
bool interrupted();

/// The name of the signal that arrived ("SIGINT", "SIGTERM"), for messages.
const char* interrupt_name();

/// The exit status of an interrupted command: 128 + the signal's number, as a shell reports a
/// process killed by it (130 for SIGINT, 143 for SIGTERM; 130 if no signal arrived here, as on
/// an MPI rank stopped by another's).
int interrupted_exit_status();

}  // namespace rovsmc::cli
