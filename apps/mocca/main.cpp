// mocca: the command-line tool. Each cmd_*.cpp registers one group of subcommands.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "mocca/common/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mocca: momentum-centred planning and control for torque-controlled humanoids"};
  app.set_version_flag("--version", MOCCA_VERSION);
  app.require_subcommand(1);

  mocca::cli::Action selected;
  mocca::cli::registerModel(app, selected);
  mocca::cli::registerSim(app, selected);
  mocca::cli::registerPushSweep(app, selected);
  mocca::cli::registerMonteCarlo(app, selected);
  mocca::cli::registerJob(app, selected);
  mocca::cli::registerCompareFeedback(app, selected);
  mocca::cli::registerReport(app, selected);
  mocca::cli::registerQp(app, selected);
  mocca::cli::registerPlan(app, selected);
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print JSON timings");
  bench->require_subcommand(1);
  mocca::cli::registerBenchHqp(*bench, selected);
  mocca::cli::registerBenchModel(*bench, selected);
  mocca::cli::registerBenchWbc(*bench, selected);
  mocca::cli::registerBenchPlan(*bench, selected);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!selected) {
    std::fprintf(stderr, "mocca: no command given (see mocca --help)\n");
    return 2;
  }
  try {
    return selected();
  } catch (const mocca::InputError& e) {
    std::fprintf(stderr, "mocca: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mocca: error: %s\n", e.what());
    return 1;
  }
}
