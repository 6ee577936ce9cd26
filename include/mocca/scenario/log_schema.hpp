#pragma once
// The run log's schema (log.csv): its columns and the row written from a tick record, side by
// side in one place so that the two cannot drift apart; and the plots drawn from those columns.
// Columns: docs/outputs.md.

#include <filesystem>
#include <string>
#include <vector>

#include "mocca/io/csv.hpp"
#include "mocca/scenario/metrics.hpp"

namespace mocca::scenario {

class LogSchema {
 public:
  /// @param feet the feet's frame names (robot model feet() order)
  /// @param joints the actuated joints' names (actuator order)
  /// @param leg_joints the joints the torque plot shows: those between the floating base and
  ///        the feet (legOfActuatedJoints()); empty: every joint
  LogSchema(std::vector<std::string> feet, std::vector<std::string> joints,
            std::vector<std::string> leg_joints = {});

  /// The header, in file order (first t_s).
  const std::vector<std::string>& columns() const { return columns_; }
  /// Writes the row of `r` (sized for this schema's feet and joints). No allocation.
  void writeRow(io::CsvWriter& log, const TickRecord& r) const;

  /// Which optional panels the base plot shows.
  struct PlotOptions {
    bool controller = false;  ///< the solve time
    bool platform = false;
    bool single_leg = false;  ///< the swing foot's tracking error
  };
  /// Draws com_momentum.png, contacts.png, torques.png and base.png into `dir` from the log at
  /// `csv`, titled after `name` (four gnuplot runs, concurrently). @throws on a failed plot
  void drawPlots(const std::filesystem::path& csv, const std::filesystem::path& dir,
                 const std::string& name, const PlotOptions& options) const;

  /// The files drawPlots() writes.
  static const std::vector<std::string>& plotFiles();

 private:
  std::vector<std::string> feet_, joints_, leg_joints_;
  std::vector<std::string> columns_;
};

}  // namespace mocca::scenario
