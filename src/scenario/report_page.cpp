// The report's page: the claims table and its figures as Markdown and HTML, and the polar plot of
// the impulse survived per direction (gnuplot, as io/plot.hpp runs it).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "mocca/io/subprocess.hpp"
#include "mocca/scenario/report.hpp"

namespace mocca::scenario {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') {
      o += "&amp;";
    } else if (c == '<') {
      o += "&lt;";
    } else if (c == '>') {
      o += "&gt;";
    } else if (c == '"') {
      o += "&quot;";
    } else {
      o += c;
    }
  }
  return o;
}

std::string mdCell(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

std::string robotLabel(const std::string& r) {
  if (r == "talos") return "TALOS";
  return r.empty() ? "all" : r;
}

std::string header(const json& s) {
  std::ostringstream o;
  o << (s.value("quick", false) ? "Reduced set (`--quick`)" : "Full set") << ": robots ";
  for (const auto& r : s["robots"]) o << robotLabel(r.get<std::string>()) << " ";
  o << "· pushes " << s["directions"].get<int>() << " directions × " << s["bisections"].get<int>()
    << " bisections · Monte-Carlo " << s["monte_carlo_runs"].get<int>() << " runs · jobs "
    << s["jobs_total"].get<int>() << " (" << s["jobs_cached"].get<int>() << " cached, "
    << s["jobs_ran"].get<int>() << " ran, " << s["jobs_not_done"].get<int>()
    << " without a result) · ";
  char b[64];
  std::snprintf(b, sizeof b, "%.1f s", s["wall_time_s"].get<double>());
  o << b << " wall · code " << s["code_version"].value("commit", std::string("?")).substr(0, 12)
    << (s["code_version"].value("diff_sha256", std::string()).empty() ? "" : " + diff");
  return o.str();
}

bool isVideo(const std::string& f) { return f.size() > 4 && f.substr(f.size() - 4) == ".mp4"; }

}  // namespace

std::string reportMarkdown(const std::vector<ClaimRow>& rows, const json& summary) {
  std::ostringstream o;
  o << "# mocca: the founding paper's claims, reproduced\n\n"
    << "Written by `mocca report` (docs/report.md). " << header(summary) << "\n\n"
    << "| # | Claim | Robot | Paper | Measured | Rule | Verdict |\n"
    << "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ClaimRow& r = rows[i];
    o << "| " << i + 1 << " | " << mdCell(r.claim) << " | " << robotLabel(r.robot) << " | "
      << mdCell(r.paper) << " | " << mdCell(r.measured) << " | " << mdCell(r.rule) << " | **"
      << r.verdict << "** |\n";
  }
  o << "\n## Figures\n";
  std::set<std::string> shown;  // a figure shared by rows (the polar plot) once
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].figures.empty()) continue;
    o << "\n### " << i + 1 << ". " << rows[i].claim << " (" << robotLabel(rows[i].robot) << ")\n\n";
    for (const auto& f : rows[i].figures) {
      if (!shown.insert(f).second) {
        o << "See [" << f << "](" << f << ") above.\n\n";
      } else if (isVideo(f)) {
        o << "[video: " << f << "](" << f << ")\n\n";
      } else {
        o << "![" << f << "](" << f << ")\n\n";
      }
    }
  }
  return o.str();
}

std::string reportHtml(const std::vector<ClaimRow>& rows, const json& summary) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
    << "<title>mocca report</title>\n<style>\n"
    << "body{font-family:sans-serif;margin:1.5em;max-width:1250px;font-size:14px}\n"
    << "table{border-collapse:collapse;width:100%}\n"
    << "th,td{border:1px solid #bbb;padding:4px 6px;vertical-align:top;text-align:left}\n"
    << "th{background:#eee}\n"
    << ".pass{background:#c8f0c8}.fail{background:#f6c6c6}.partly{background:#f6e7b0}\n"
    << ".not-run,.not-yet{background:#e4e4e4}.incomplete{background:#f3d2a8}\n"
    << "td.v{font-weight:bold;white-space:nowrap}\n"
    << "figure{display:inline-block;margin:4px;vertical-align:top}\n"
    << "figure img,figure video{max-width:600px;border:1px solid #ccc}\n"
    << "figcaption{font-size:12px;color:#555}\n</style></head><body>\n"
    << "<h1>mocca: the founding paper's claims, reproduced</h1>\n<p>Written by <code>mocca "
       "report</code> (docs/report.md). "
    << esc(header(summary)) << "</p>\n"
    << "<table>\n<tr><th>#</th><th>Claim</th><th>Robot</th><th>Paper</th><th>Measured</th>"
       "<th>Rule</th><th>Verdict</th></tr>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ClaimRow& r = rows[i];
    std::string cls = r.verdict;
    for (char& c : cls) c = c == ' ' ? '-' : c;
    o << "<tr><td>" << i + 1 << "</td><td>" << esc(r.claim);
    if (!r.figures.empty()) o << " <a href=\"#f" << i + 1 << "\">(figures)</a>";
    o << "</td><td>" << esc(robotLabel(r.robot)) << "</td><td>" << esc(r.paper) << "</td><td>"
      << esc(r.measured) << "</td><td>" << esc(r.rule) << "</td><td class=\"v " << cls << "\">"
      << esc(r.verdict) << "</td></tr>\n";
  }
  o << "</table>\n<h2>Figures</h2>\n";
  std::set<std::string> shown;  // a figure shared by rows (the polar plot) once
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].figures.empty()) continue;
    o << "<h3 id=\"f" << i + 1 << "\">" << i + 1 << ". " << esc(rows[i].claim) << " ("
      << esc(robotLabel(rows[i].robot)) << ")</h3>\n";
    for (const auto& f : rows[i].figures) {
      if (!shown.insert(f).second) {
        o << "<p>See <a href=\"" << esc(f) << "\">" << esc(f) << "</a> above.</p>\n";
        continue;
      }
      o << "<figure>";
      if (isVideo(f)) {
        o << "<video controls preload=\"metadata\" src=\"" << esc(f) << "\"></video>";
      } else {
        o << "<a href=\"" << esc(f) << "\"><img src=\"" << esc(f) << "\" alt=\"" << esc(f)
          << "\"></a>";
      }
      o << "<figcaption>" << esc(f) << "</figcaption></figure>\n";
    }
  }
  o << "</body></html>\n";
  return o.str();
}

void plotPolar(const fs::path& png, const std::string& title,
               const std::vector<PolarSeries>& series) {
  double rmax = 0.0;
  std::ostringstream s;
  s << "set terminal pngcairo size 700,700 enhanced font 'sans,10'\n"
    << "set output '" << png.string() << "'\n"
    << "set title \"" << title << "\"\n"
    << "set polar\nset angles radians\nset size square\nunset border\nunset xtics\nunset ytics\n"
    << "set grid polar pi/4\nset rtics\nset key outside bottom center horizontal\n"
    << "set ttics 0,45 format '%g°'\n";
  std::ostringstream data;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& ps = series[k];
    data << "$s" << k << " << EOD\n";
    const std::size_t n = ps.angle_rad.size();
    for (std::size_t i = 0; i <= n && n > 0; ++i) {
      const std::size_t j = i % n;  // closed
      const double v = ps.value[j];
      if (std::isfinite(v)) {
        data << ps.angle_rad[j] << " " << v << "\n";
        rmax = std::max(rmax, v);
      } else {
        data << "\n";
      }
    }
    data << "EOD\n";
  }
  s << data.str() << "set rrange [0:" << (rmax > 0.0 ? 1.1 * rmax : 1.0) << "]\nplot ";
  for (std::size_t k = 0; k < series.size(); ++k) {
    // The bound grey and dashed, then distinct colours (PD red, LQR blue).
    static const char* const kStyle[] = {"lc rgb '#777777' dt 2 lw 2 pt 6",
                                         "lc rgb '#d62728' lw 2 pt 7", "lc rgb '#1f77b4' lw 2 pt 5",
                                         "lc rgb '#2ca02c' lw 2 pt 9"};
    s << (k ? ", " : "") << "$s" << k << " using 1:2 with linespoints " << kStyle[k % 4]
      << " ps 0.9 title \"" << series[k].title << "\"";
  }
  s << "\nset output\n";
  const fs::path script = png.string() + ".gp";
  std::error_code ec;
  fs::create_directories(png.parent_path(), ec);
  fs::remove(png, ec);
  std::ofstream(script) << s.str();
  const io::detail::ProcessResult r =
      io::detail::runProcess({"gnuplot", script.string()}, "install gnuplot-nox");
  fs::remove(script, ec);
  if (r.exit_code != 0 || !fs::exists(png, ec)) {
    throw std::runtime_error("gnuplot failed on the polar plot " + png.string() + ": " + r.output);
  }
}

}  // namespace mocca::scenario
