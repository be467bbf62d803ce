#pragma once
// SIGINT / SIGTERM turn into a flag that node loops poll; nothing else runs in the handler.
namespace follow::node {

/// Installs the handlers (idempotent). When FOLLOW_PARENT_PID names this process's
/// parent (the orchestrator sets it), the node also gets SIGTERM when the parent dies,
/// even by SIGKILL, so no node outlives the run that started it.
void install_shutdown_handlers();
/// True once SIGINT or SIGTERM arrived.
bool shutdown_requested();
/// The signal that asked for shutdown, 0 if none.
int shutdown_signal();

}  // namespace follow::node
