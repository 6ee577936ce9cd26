// Placeholder until the qp module lands: `mocca qp solve` and `mocca bench hqp`.
#include "commands.hpp"

namespace mocca::cli {
void registerQp(CLI::App&, Action&) {}
void registerBenchHqp(CLI::App&, Action&) {}
}  // namespace mocca::cli
