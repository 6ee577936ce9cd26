#include "commands.hpp"

namespace mocca::cli {
void registerModel(CLI::App&, Action&) {}
void registerSim(CLI::App&, Action&) {}
void registerBenchModel(CLI::App&, Action&) {}
}  // namespace mocca::cli
