// Placeholder until the planner lands: `mocca plan` and `mocca bench plan`.
#include "commands.hpp"

namespace mocca::cli {
void registerPlan(CLI::App&, Action&) {}
void registerBenchPlan(CLI::App&, Action&) {}
}  // namespace mocca::cli
