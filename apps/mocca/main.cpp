// mocca: the command-line tool. Each cmd_*.cpp registers one group of subcommands.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "mocca/common/error.hpp"

namespace {

// The command line parsed and the selected command run; its errors propagate to main().
int run(int argc, char** argv) {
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
  return selected();
}

}  // namespace

// Every exception ends here (bad input: exit 2, anything else: 1), the set-up's included: none
// escapes main().
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const mocca::InputError& e) {
    std::fprintf(stderr, "mocca: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mocca: error: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "mocca: error: an exception of unknown type\n");
    return 1;
  }
}
