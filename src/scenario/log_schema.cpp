#include "mocca/scenario/log_schema.hpp"

#include <future>

#include "mocca/io/plot.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;

LogSchema::LogSchema(std::vector<std::string> feet, std::vector<std::string> joints,
                     std::vector<std::string> leg_joints)
    : feet_(std::move(feet)), joints_(std::move(joints)), leg_joints_(std::move(leg_joints)) {
  // Keep in step with writeRow() below.
  auto& cols = columns_;
  cols = {"t_s"};
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("com_") + a + "_m");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("com_ref_") + a + "_m");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("l_") + a + "_ns");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("kappa_") + a + "_nms");
  cols.push_back("base_z_m");
  cols.push_back("base_tilt_rad");
  for (const auto& n : feet_) {
    for (const char* a : {"fx", "fy", "fz"}) cols.push_back(n + "_" + a + "_n");
    for (const char* a : {"tx", "ty", "tz"}) cols.push_back(n + "_" + a + "_nm");
    cols.push_back(n + "_cop_x_m");
    cols.push_back(n + "_cop_y_m");
  }
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("push_") + a + "_n");
  for (const auto& j : joints_) cols.push_back("tau_" + j + "_nm");
  for (const auto& j : joints_) cols.push_back("q_" + j + "_rad");
  cols.push_back("other_contacts");
  cols.push_back("solve_time_us");
  cols.push_back("controller_ok");
  cols.push_back("hard_slack");
  cols.push_back("swing_error_m");
  cols.push_back("platform");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("ldot_error_") + a + "_n");
  for (const char* a : {"x", "y", "z"}) cols.push_back(std::string("kdot_error_") + a + "_nm");
}

void LogSchema::writeRow(io::CsvWriter& log, const TickRecord& r) const {
  // Keep in step with the constructor's columns above.
  log.add(r.t_s);
  log.add(r.com_m);
  log.add(r.com_ref_m);
  log.add(r.momentum);
  log.add(r.base_z_m);
  log.add(r.base_tilt_rad);
  for (std::size_t i = 0; i < feet_.size(); ++i) {
    log.add(r.feet[i].wrench);
    log.add(r.feet[i].cop());
  }
  log.add(r.push_force_n);
  log.add(r.tau_nm);
  log.add(r.q_actuated_rad);
  log.add(static_cast<double>(r.other_contacts));
  log.add(r.solve_us);
  log.add(r.controller_ok ? 1.0 : 0.0);
  log.add(r.hard_slack);
  log.add(r.swing_error_m);
  log.add(r.platform_position);
  log.add(r.momentum_rate_error);
  log.endRow();  // throws unless the count matches the columns
}

const std::vector<std::string>& LogSchema::plotFiles() {
  static const std::vector<std::string> files = {"com_momentum.png", "contacts.png", "torques.png",
                                                 "base.png"};
  return files;
}

void LogSchema::drawPlots(const fs::path& csv_path, const fs::path& dir, const std::string& name,
                          const PlotOptions& options) const {
  std::vector<std::future<void>> plots;
  auto draw = [&](const fs::path& png, io::MultiPlotSpec plot) {
    plots.push_back(std::async(std::launch::async, [&csv_path, png, plot = std::move(plot)] {
      io::plotCsvPanels(csv_path, png, plot);
    }));
  };
  draw(dir / "com_momentum.png",
       {.title = name + ": centre of mass and centroidal momentum",
        .panels = {{.title = "CoM, horizontal (measured and reference)",
                    .y_columns = {"com_x_m", "com_y_m", "com_ref_x_m", "com_ref_y_m"}},
                   {.title = "CoM height", .y_columns = {"com_z_m", "com_ref_z_m"}},
                   {.title = "linear momentum", .y_columns = {"l_x_ns", "l_y_ns", "l_z_ns"}},
                   {.title = "angular momentum about the CoM",
                    .y_columns = {"kappa_x_nms", "kappa_y_nms", "kappa_z_nms"},
                    .y_label = "[N·m·s]"}}});
  std::vector<io::PlotPanel> wrench_panels;
  for (const auto& n : feet_) {
    wrench_panels.push_back(
        {.title = n + " force (sole frame)", .y_columns = {n + "_fx_n", n + "_fy_n", n + "_fz_n"}});
    wrench_panels.push_back({.title = n + " centre of pressure (sole frame)",
                             .y_columns = {n + "_cop_x_m", n + "_cop_y_m"}});
  }
  wrench_panels.push_back({.title = "push", .y_columns = {"push_x_n", "push_y_n", "push_z_n"}});
  draw(dir / "contacts.png",
       {.title = name + ": measured contact wrenches", .panels = wrench_panels});
  // The leg joints (between the floating base and the feet, from the model); all joints when
  // none were given.
  std::vector<std::string> leg_taus;
  for (const auto& j : leg_joints_) leg_taus.push_back("tau_" + j + "_nm");
  if (leg_taus.empty()) {
    for (const auto& j : joints_) leg_taus.push_back("tau_" + j + "_nm");
  }
  plots.push_back(std::async(std::launch::async, [&csv_path, &dir, &name, leg_taus] {
    io::plotCsv(csv_path, dir / "torques.png",
                {.title = name + ": leg joint torques (commanded)", .y_columns = leg_taus});
  }));
  std::vector<io::PlotPanel> base_panels = {{.title = "base height", .y_columns = {"base_z_m"}},
                                            {.title = "base tilt", .y_columns = {"base_tilt_rad"}}};
  if (options.controller) {
    base_panels.push_back({.title = "controller solve time", .y_columns = {"solve_time_us"}});
  }
  if (options.platform) {
    base_panels.push_back({.title = "platform position", .y_columns = {"platform"}});
  }
  if (options.single_leg) {
    base_panels.push_back({.title = "swing-foot tracking error", .y_columns = {"swing_error_m"}});
  }
  draw(dir / "base.png", {.title = name + ": base and controller", .panels = base_panels});
  for (auto& p : plots) p.wait();
  for (auto& p : plots) p.get();  // rethrows a failure
}

}  // namespace mocca::scenario
