// The PD-vs-LQR comparison's summary: reads each run group's sweep and half-bound results and
// writes summary.md, one sweep and one half-bound CSV and plot per case (robot, layout, support),
// and the acceptance checks of issue 20 (docs/outputs.md "compare-feedback").
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "feedback_comparison_detail.hpp"
#include "mocca/io/csv.hpp"
#include "mocca/io/json.hpp"
#include "mocca/io/plot.hpp"
#include "mocca/scenario/feedback_comparison.hpp"
#include "mocca/scenario/scenario.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;
using nlohmann::json;

namespace detail {

namespace {

const std::array<const char*, 3> kLaws = {"pd", "pd_matched", "lqr"};
const std::array<const char*, 2> kBodies = {"pelvis", "torso"};

json readOr(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return nullptr;
  try {
    return io::readJsonFile(file);
  } catch (const std::exception&) {
    return nullptr;
  }
}

// Built whole from its files (readLaw), never default-constructed: the implicit default
// constructor would be noexcept and default-construct json, whose noexcept basic_json(nullptr)
// clang-tidy's bugprone-exception-escape follows into an unreachable JSON_THROW of
// json_value(value_t) (nlohmann marks its own constructor NOLINT for that). std::array, not a
// C array: the implicit move constructor's array loop index (__i0) trips
// bugprone-reserved-identifier.
struct LawData {
  std::array<json, 2> sweep;  ///< pelvis, torso metrics.json (null if missing)
  json half;                  ///< half/result.json
};

// A run group's results (each null if missing or unreadable).
LawData readLaw(const fs::path& dir) {
  return LawData{
      {readOr(dir / "sweep-pelvis" / "metrics.json"), readOr(dir / "sweep-torso" / "metrics.json")},
      readOr(dir / "half" / "result.json")};
}

std::string fmt(double x, const char* f = "%.2f") {
  if (std::isnan(x)) return "–";
  if (std::isinf(x)) return "∞";
  char b[64];
  std::snprintf(b, sizeof(b), f, x);
  return b;
}

// Issue 20's acceptance of the LQR (`dl`) against `base` (`db`), both pushed bodies.
json acceptance(const LawData& dl, const LawData& db, const std::string& base, int bisections) {
  const std::vector<SweepPair> sweeps = {{kBodies[0], dl.sweep[0], db.sweep[0]},
                                         {kBodies[1], dl.sweep[1], db.sweep[1]}};
  json a = feedbackAcceptance(sweeps, dl.half, db.half, bisections);
  a["against"] = base;
  return a;
}

void writeCaseCsvAndPlots(const fs::path& out, const std::string& tag, const std::string& title,
                          const std::map<std::string, LawData>& d, int dirs) {
  std::vector<std::string> cols = {"t_s", "direction_deg", "bound_ns"};
  for (const char* body : kBodies) {
    for (const char* law : kLaws) cols.push_back(std::string(law) + "_" + body + "_survived_ns");
  }
  const fs::path sweep_csv = out / (tag + "-sweep.csv");
  {
    io::CsvWriter csv(sweep_csv, cols);
    for (int i = 0; i < dirs; ++i) {
      csv.add(i);
      csv.add(360.0 * i / dirs);
      const json& s0 = d.at("pd").sweep[0];
      csv.add(directionNumber(s0, i, "capture_point_bound_ns"));
      for (int b = 0; b < 2; ++b) {
        for (const char* law : kLaws) {
          const json& s = d.at(law).sweep[b];
          csv.add(directionNumber(s, i, "survived_ns"));
        }
      }
      csv.endRow();
    }
    csv.close();
  }
  io::plotCsv(sweep_csv, out / (tag + "-sweep.png"),
              {.title = title + ": largest impulse survived (PD, matched PD, LQR)",
               .x_column = "direction_deg",
               .x_label = "push direction [deg]",
               .y_columns = std::vector<std::string>(cols.begin() + 2, cols.end()),
               .decimate = false});

  const std::array<const char*, 4> keys = {"peak_com_deviation_m", "recovery_time_s",
                                           "linear_settling_time_s", "angular_settling_time_s"};
  std::vector<std::string> hcols = {"t_s", "direction_deg"};
  for (const char* k : keys) {
    for (const char* law : kLaws) hcols.push_back(std::string(law) + "_" + k);
  }
  const fs::path half_csv = out / (tag + "-half.csv");
  {
    io::CsvWriter csv(half_csv, hcols);
    for (int i = 0; i < dirs; ++i) {
      csv.add(i);
      csv.add(360.0 * i / dirs);
      for (const char* k : keys) {
        for (const char* law : kLaws) {
          const json& h = d.at(law).half;
          csv.add(directionNumber(h, i, k));
        }
      }
      csv.endRow();
    }
    csv.close();
  }
  io::MultiPlotSpec mp{.title = title + ": half the capture-point bound at the pelvis",
                       .x_column = "direction_deg",
                       .x_label = "push direction [deg]",
                       .panels = {},
                       .decimate = false};
  const std::array<const char*, 4> names = {"peak CoM deviation", "recovery time (5 mm)",
                                            "linear momentum settling (10 %)",
                                            "angular momentum settling (10 %)"};
  for (int k = 0; k < 4; ++k) {
    io::PlotPanel p{.title = names[k], .y_columns = {}, .y_label = {}, .legend = {}};
    for (const char* law : kLaws) {
      p.y_columns.push_back(std::string(law) + "_" + keys[k]);
      p.legend.push_back(law);
    }
    mp.panels.push_back(p);
  }
  io::plotCsvPanels(half_csv, out / (tag + "-half.png"), mp);
}

void markdownCase(std::ostream& md, const std::string& title,
                  const std::map<std::string, LawData>& d, int dirs, const json& acc) {
  md << "### " << title << "\n\nLargest impulse survived [N·s] (bisection on [0, 2 × bound]):\n\n"
     << "| dir [°] | bound | pelvis PD | pelvis PD matched | pelvis LQR | torso PD | torso PD "
        "matched | torso LQR |\n|---|---|---|---|---|---|---|---|\n";
  for (int i = 0; i < dirs; ++i) {
    const json& s0 = d.at("pd").sweep[0];
    md << "| " << fmt(360.0 * i / dirs, "%.0f") << " | "
       << fmt(directionNumber(s0, i, "capture_point_bound_ns"), "%.1f");
    for (int b = 0; b < 2; ++b) {
      for (const char* law : kLaws) {
        const json& s = d.at(law).sweep[b];
        md << " | " << fmt(directionNumber(s, i, "survived_ns"), "%.1f");
      }
    }
    md << " |\n";
  }
  md << "\nAt half the bound, pelvis push (PD / PD matched / LQR): peak CoM deviation [mm], "
        "recovery time [s] (last > 5 mm after the push), linear and angular momentum settling "
        "[s] (last > 10 % of the peak deviation from the unpushed run; – not settled):\n\n"
     << "| dir [°] | impulse [N·s] | peak dev | recovery | linear settling | angular settling "
        "|\n|---|---|---|---|---|---|\n";
  auto triple = [&](int i, const char* key, double scale, const char* f) {
    std::string s;
    for (const char* law : kLaws) {
      const json& h = d.at(law).half;
      if (!s.empty()) s += " / ";
      s += fmt(scale * directionNumber(h, i, key), f);
    }
    return s;
  };
  for (int i = 0; i < dirs; ++i) {
    const json& h = d.at("pd").half;
    md << "| " << fmt(360.0 * i / dirs, "%.0f") << " | "
       << fmt(directionNumber(h, i, "impulse_ns"), "%.1f") << " | "
       << triple(i, "peak_com_deviation_m", 1e3, "%.1f") << " | "
       << triple(i, "recovery_time_s", 1.0, "%.2f") << " | "
       << triple(i, "linear_settling_time_s", 1.0, "%.2f") << " | "
       << triple(i, "angular_settling_time_s", 1.0, "%.2f") << " |\n";
  }
  md << "\nRealised − desired momentum rate, unpushed run, RMS (max): ";
  for (const char* law : kLaws) {
    const json& h = d.at(law).half;
    const json u = h.is_null() ? json(nullptr) : h["unpushed"];
    md << law << " linear " << fmt(io::numberOr(u, "rms_linear_rate_error_n"), "%.2g") << " N ("
       << fmt(io::numberOr(u, "max_linear_rate_error_n"), "%.2g") << "), angular "
       << fmt(io::numberOr(u, "rms_angular_rate_error_nm"), "%.2g") << " N·m ("
       << fmt(io::numberOr(u, "max_angular_rate_error_nm"), "%.2g") << "); ";
  }
  md << "\n\n";
  for (const auto& a : acc) {
    if (a["sweeps_missing"].get<int>() > 0) {
      md << "Acceptance, LQR against " << a["against"].get<std::string>() << ": **not judged** ("
         << a["sweeps_missing"].get<int>() << " of its sweeps have no result).\n\n";
      continue;
    }
    md << "Acceptance, LQR against " << a["against"].get<std::string>() << ": survives ≥ its "
       << "impulse − one step in every direction and body: "
       << (a["survive_ok"].get<bool>() ? "yes" : "**no**") << " (" << a["survive_misses"].get<int>()
       << " misses); peak deviation and recovery ≤ in " << a["directions_better"].get<int>()
       << " of " << a["directions_compared"].get<int>() << " directions (peak alone "
       << a["directions_peak_le"].get<int>() << ", recovery alone "
       << a["directions_recovery_le"].get<int>() << "; needed " << a["directions_needed"].get<int>()
       << ": " << (a["half_bound_ok"].get<bool>() ? "met" : "not met")
       << "); both: " << (a["ok"].get<bool>() ? "**met**" : "**not met**") << ".\n\n";
  }
}

}  // namespace

json summarise(const std::vector<Group>& groups, const FeedbackComparisonOptions& o, int dirs,
               int bisections) {
  // Cases in order of first appearance.
  std::vector<std::string> order;
  std::map<std::string, std::map<std::string, LawData>> cases;
  std::map<std::string, const Group*> first;
  for (const auto& g : groups) {
    const std::string tag = g.robot + "-" + g.layout + "-" + g.support;
    if (!cases.count(tag)) {
      order.push_back(tag);
      first[tag] = &g;
    }
    cases[tag].insert_or_assign(g.law, readLaw(g.dir));
  }
  json summary;
  summary["directions"] = dirs;
  summary["bisections"] = bisections;
  summary["quick"] = o.quick;
  summary["cases"] = json::array();
  std::ostringstream md;
  md << "# PD vs LQR momentum feedback (`mocca compare-feedback`)\n\n"
     << dirs << " directions, " << bisections
     << " bisections; half-bound pushes at the pelvis with the shipped PD's bound.\n\n";
  for (const auto& tag : order) {
    const Group& g = *first[tag];
    const auto& d = cases[tag];
    json acc = json::array();
    acc.push_back(acceptance(d.at("lqr"), d.at("pd"), "pd", bisections));
    acc.push_back(acceptance(d.at("lqr"), d.at("pd_matched"), "pd_matched", bisections));
    // The paper layout's LQR (all momentum rows at level 3) against the shipped PD (κ̇ at level 4).
    const std::string dflt = g.robot + "-default-" + g.support;
    if (g.layout == "level3" && cases.count(dflt)) {
      acc.push_back(
          acceptance(d.at("lqr"), cases.at(dflt).at("pd"), "pd (shipped layout)", bisections));
    }
    json c = {{"robot", g.robot}, {"layout", g.layout}, {"support", g.support}};
    c["acceptance"] = acc;
    for (const char* law : kLaws) {
      const LawData& ld = d.at(law);
      c["laws"][law] = {
          {"sweep_pelvis", ld.sweep[0]}, {"sweep_torso", ld.sweep[1]}, {"half_bound", ld.half}};
    }
    summary["cases"].push_back(c);
    const std::string title =
        g.robot + ", " + g.support + " support, " +
        (g.layout == "default" ? "shipped layout (κ̇ at level 4)"
                               : "paper layout (all momentum rows at level 3)");
    try {
      writeCaseCsvAndPlots(o.out_dir, tag, title, d, dirs);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "compare-feedback: plots of %s: %s\n", tag.c_str(), e.what());
    }
    markdownCase(md, title, d, dirs, acc);
  }
  std::ofstream(o.out_dir / "summary.md") << md.str();
  return summary;
}

}  // namespace detail

}  // namespace mocca::scenario
