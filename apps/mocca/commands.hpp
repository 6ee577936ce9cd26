#pragma once
// Subcommand registration for the mocca CLI. Each register function adds its subcommands to the
// given parent and, through a parse callback, stores the action to run in `selected`. Actions
// return the process exit code; they throw mocca::InputError for bad user input (exit code 2).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "mocca/scenario/scenario.hpp"

namespace mocca::cli {

using Action = std::function<int()>;

void registerModel(CLI::App& app, Action& selected);  // mocca model info ROBOT.yaml
void registerSim(CLI::App& app, Action& selected);    // mocca sim SCENARIO.yaml --out DIR
void registerPushSweep(CLI::App& app,
                       Action& selected);  // mocca push-sweep SCENARIO.yaml --out DIR
void registerMonteCarlo(CLI::App& app, Action& selected);  // mocca monte-carlo SCENARIO --out DIR
void registerJob(CLI::App& app, Action& selected);         // mocca job run DIR
void registerCompareFeedback(CLI::App& app,
                             Action& selected);              // mocca compare-feedback --out DIR
void registerReport(CLI::App& app, Action& selected);        // mocca report --out DIR
void registerQp(CLI::App& app, Action& selected);            // mocca qp solve FILE
void registerPlan(CLI::App& app, Action& selected);          // mocca plan PLAN.yaml --out DIR
void registerBenchPlan(CLI::App& bench, Action& selected);   // mocca bench plan
void registerBenchHqp(CLI::App& bench, Action& selected);    // mocca bench hqp
void registerBenchModel(CLI::App& bench, Action& selected);  // mocca bench model
void registerBenchWbc(CLI::App& bench, Action& selected);    // mocca bench wbc

/// The scenario, its wbc controller description replaced by `controller` unless empty.
/// @throws InputError if `controller` is given for a scenario that is not wbc-controlled
scenario::ScenarioSpec loadScenarioWith(const std::string& file, const std::string& controller);

}  // namespace mocca::cli
