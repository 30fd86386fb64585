// The HTML report's writer: escaping, one figure per point with its axis labels, the table and
// the verdict rule on the page, compare paper's claims table, the write through a temporary name
// and the refusal to overwrite; the SVG charts' ticks and range checks.
// (tests/compare/report_render_test.py opens the page in a browser.)
#include "siloscope/compare/html_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "siloscope/compare/analysis.hpp"
#include "siloscope/compare/ensemble.hpp"
#include "siloscope/compare/job_runner.hpp"
#include "siloscope/compare/profile_file.hpp"
#include "test_support.hpp"

namespace sc = siloscope::compare;
namespace fs = std::filesystem;

namespace {

const std::string kLammps = std::string(SILOSCOPE_TEST_DATA_DIR) + "/lammps/";

// The two committed LAMMPS profiles (R = 10 d, mu_w = 0.5) as one analysed point.
const sc::PointResult& lammps_point() {
  static const sc::PointResult point = [] {
    sc::ProfileFileOptions o;
    o.stress_column = "v_szz";
    o.radius = 10.0;
    o.mu_w = 0.5;
    std::vector<sc::ExternalProfile> seeds;
    for (const char* name : {"silo_seed1.profile", "silo_seed2.profile"})
      seeds.push_back(sc::read_profile_file(kLammps + name, o));
    sc::AnalysisOptions analysis;
    analysis.verdict.resamples = 20;  // the page, not the interval, is under test
    sc::PointResult p;
    p.mu_w = 0.5;
    p.analysis = sc::analyze(sc::make_profile_ensemble(seeds, sc::EnsembleOptions{}), analysis);
    return p;
  }();
  return point;
}

std::vector<sc::PointResult> rows(std::size_t n) {
  std::vector<sc::PointResult> out(n, lammps_point());
  for (std::size_t i = 0; i < n; ++i) out[i].mu_w = 0.5 + 0.1 * static_cast<double>(i);
  return out;
}

sc::Provenance provenance(const std::string& command) {
  sc::Provenance p;
  p.command_line = command;
  p.version = "0.1.0";
  p.results_revision = 2;
  p.compiler = "g++ test";
  return p;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(HtmlReport, EscapesTheCommandLine) {
  const std::string page =
      sc::html_report(rows(1), sc::ReportContext{}, provenance("compare --results 'a<b&c' \"x\""));
  EXPECT_NE(page.find("compare --results &#39;a&lt;b&amp;c&#39; &quot;x&quot;"), std::string::npos);
  EXPECT_EQ(page.find("a<b"), std::string::npos);
  EXPECT_EQ(page.find("b&c"), std::string::npos);
}

TEST(HtmlReport, QuotesTheCommandAsAShellWouldTakeItBack) {
  const char* argv[] = {"compare", "--results", "my results", "--mu", "0.2..1.0", "--x", "it's"};
  const sc::Provenance p = sc::this_build(7, argv);
  EXPECT_EQ(p.command_line, "compare --results 'my results' --mu 0.2..1.0 --x 'it'\\''s'");
  EXPECT_FALSE(p.version.empty());
  EXPECT_GE(p.results_revision, 1);
  EXPECT_FALSE(p.compiler.empty());
}

TEST(HtmlReport, OneSizedFigurePerPointWithAxisLabels) {
  const std::string page = sc::html_report(rows(3), sc::ReportContext{}, provenance("compare"));
  EXPECT_EQ(count(page, "<svg "), 3u);
  EXPECT_EQ(count(page, "</svg>"), 3u);
  const std::regex size("<svg [^>]*width=\"([0-9.]+)\" height=\"([0-9.]+)\"");
  std::size_t sized = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), size); it != std::sregex_iterator();
       ++it) {
    EXPECT_GT(std::stod((*it)[1]), 100.0);
    EXPECT_GT(std::stod((*it)[2]), 100.0);
    ++sized;
  }
  EXPECT_EQ(sized, 3u);
  // Each figure: the profile panel and the residual panel, both with labelled axes and units.
  EXPECT_EQ(count(page, ">depth h below the free surface (d)</text>"), 6u);
  EXPECT_EQ(count(page, ">vertical stress σzz (m g/d²)</text>"), 3u);
  EXPECT_EQ(count(page, ">(data − fit) / fit weight</text>"), 3u);
  // Clip paths are named apart: ids are unique in a page.
  std::set<std::string> ids;
  const std::regex id("id=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(page.begin(), page.end(), id); it != std::sregex_iterator();
       ++it)
    EXPECT_TRUE(ids.insert((*it)[1]).second) << "duplicate id " << (*it)[1];
  // Two seeds: error bars on the data.
  EXPECT_GT(count(page, "h6M"), 10u);
}

TEST(HtmlReport, HoldsTheTableTheVerdictRuleAndTheVersions) {
  const std::vector<sc::PointResult> r = rows(2);
  sc::ReportContext context;
  context.rule.tolerance = 0.07;
  const std::string page = sc::html_report(r, context, provenance("compare --report"));
  const sc::Assessment& s = r.front().analysis.assessment;
  ASSERT_FALSE(s.verdict.empty());
  // The verdict rule in words, with the tolerance given.
  EXPECT_NE(
      page.find("<b>Janssen holds</b> when the whole interval lies within the tolerance of 7 %"),
      std::string::npos);
  // Every cell of the Markdown table is on the page.
  for (const sc::TextTable& t : sc::table_cells(r)) {
    for (const std::string& h : t.header)
      EXPECT_NE(page.find(std::string("<th>").append(sc::xml_escape(h)).append("</th>")),
                std::string::npos)
          << h;
    for (const auto& row : t.rows)
      for (const std::string& cell : row)
        EXPECT_NE(page.find(std::string(">").append(sc::xml_escape(cell)).append("</td>")),
                  std::string::npos)
            << cell;
  }
  EXPECT_NE(page.find("<dt>DEM results revision</dt><dd>2</dd>"), std::string::npos);
  EXPECT_NE(page.find("<dd>g++ test</dd>"), std::string::npos);
  // Self-contained: nothing fetched.
  EXPECT_EQ(page.find("src="), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
}

TEST(HtmlReport, WritesThroughATemporaryNameAndRefusesToOverwrite) {
  const fs::path dir = sc::testing::scratch_dir("html");
  const fs::path path = dir / "report.html";
  sc::write_html_report(path, rows(1), sc::ReportContext{}, provenance("first"), false);
  EXPECT_NE(read(path).find("first"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "report.html.tmp"));
  try {
    sc::write_html_report(path, rows(1), sc::ReportContext{}, provenance("second"), false);
    ADD_FAILURE() << "overwrote without --force";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("exists; pass --force"), std::string::npos) << e.what();
  }
  EXPECT_NE(read(path).find("first"), std::string::npos);
  sc::write_html_report(path, rows(1), sc::ReportContext{}, provenance("second"), true);
  EXPECT_NE(read(path).find("second"), std::string::npos);
  fs::remove_all(dir);
}

TEST(HtmlReport, CompareRefusesAnExistingReportBeforeAnyWork) {
  const fs::path dir = sc::testing::scratch_dir("html-cli");
  const std::vector<std::string> args{sc::testing::compare_executable(),
                                      "--profile",
                                      kLammps + "silo_seed1.profile",
                                      kLammps + "silo_seed2.profile",
                                      "--radius",
                                      "10",
                                      "--profile-mu-w",
                                      "0.5",
                                      "--stress-column",
                                      "v_szz",
                                      "--results",
                                      (dir / "results").string(),
                                      "--no-plots",
                                      "--report",
                                      "--resamples",
                                      "200"};
  const sc::CommandOutput first = sc::capture(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const fs::path page = dir / "results" / "report.html";
  ASSERT_TRUE(fs::exists(page));
  fs::remove(dir / "results" / "table.md");
  const sc::CommandOutput again = sc::capture(args);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_EQ(again.err.rfind("compare: error: report '", 0), 0u) << again.err;
  EXPECT_NE(again.err.find("exists; pass --force to overwrite it"), std::string::npos) << again.err;
  EXPECT_FALSE(fs::exists(dir / "results" / "table.md")) << "wrote the tables before refusing";
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  const sc::CommandOutput third = sc::capture(forced);
  EXPECT_EQ(third.exit_code, 0) << third.err;
  EXPECT_TRUE(fs::exists(dir / "results" / "table.md"));
  fs::remove_all(dir);
}

TEST(HtmlReport, ShowsTheClaimsEscapedInATable) {
  const std::vector<sc::ClaimRow> claims{
      {"larger <beads> give a larger M_app", "0.61 +- 0.02 & 0.55", "holds", "d=4 > d=1"},
      {"mu_w \"high\" fits Janssen", "mu_w 0.6: breaks down", "contradicted", "a < b"}};
  const std::string page =
      sc::html_report(rows(1), sc::ReportContext{}, provenance("compare paper"), claims);
  const std::size_t section = page.find("<h2 id=\"claims\">The paper's claims</h2>");
  ASSERT_NE(section, std::string::npos);
  const std::size_t table = page.find("<table class=\"claims\">", section);
  const std::size_t end = page.find("</table>", table);
  ASSERT_NE(table, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const std::string cells = page.substr(table, end - table);
  EXPECT_EQ(count(cells, "<tr><td"), 2u);
  for (const char* text :
       {"larger &lt;beads&gt; give a larger M_app", "0.61 +- 0.02 &amp; 0.55", "<b>holds</b>",
        "mu_w &quot;high&quot; fits Janssen", "<b>contradicted</b>", "a &lt; b"})
    EXPECT_NE(cells.find(text), std::string::npos) << text;
  EXPECT_EQ(page.find("<beads>"), std::string::npos);
  EXPECT_LT(section, page.find("id=\"points\"")) << "the point profiles are still on the page";
  EXPECT_EQ(count(page, "<svg "), 1u);
  // Without claims the section is absent; with claims and no rows the profile sections are.
  EXPECT_EQ(sc::html_report(rows(1), sc::ReportContext{}, provenance("x")).find("id=\"claims\""),
            std::string::npos);
  const std::string only = sc::html_report({}, sc::ReportContext{}, provenance("x"), claims);
  EXPECT_NE(only.find("<b>contradicted</b>"), std::string::npos);
  EXPECT_EQ(only.find("id=\"points\""), std::string::npos);
}

TEST(HtmlReport, ComparePaperWritesTheClaimsWithoutAnyDemRun) {
  const fs::path dir = sc::testing::scratch_dir("paper-report");
  const fs::path log = dir / "dem.log";
  const std::vector<std::string> args{sc::testing::compare_executable(),
                                      "paper",
                                      "--figure",
                                      "claims",
                                      "--scale",
                                      "reduced",
                                      "--seeds",
                                      "2",
                                      "--cached-only",
                                      "--results",
                                      (dir / "results").string(),
                                      "--cache",
                                      (dir / "empty-cache").string(),
                                      "--dem",
                                      sc::testing::write_fake_dem(dir, log).string(),
                                      "--gnuplot",
                                      "false",
                                      "--report"};
  const sc::CommandOutput first = sc::capture(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_FALSE(fs::exists(log)) << "ran dem with --cached-only";
  const std::string page = read(dir / "results" / "report.html");
  const std::size_t section = page.find("<h2 id=\"claims\">The paper's claims</h2>");
  ASSERT_NE(section, std::string::npos) << page.substr(0, 2000);
  EXPECT_EQ(count(page, "<tr><td class=\"num\">"), 6u);
  EXPECT_NE(page.find("no Fig. 5 point ran"), std::string::npos);
  EXPECT_NE(page.find("compare paper --figure claims"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "results" / "report.html.tmp"));
  fs::remove(dir / "results" / "claims.md");
  const sc::CommandOutput again = sc::capture(args);
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("exists; pass --force to overwrite it"), std::string::npos) << again.err;
  EXPECT_FALSE(fs::exists(dir / "results" / "claims.md")) << "wrote the claims before refusing";
  std::vector<std::string> forced = args;
  forced.push_back("--force");
  EXPECT_EQ(sc::capture(forced).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "results" / "claims.md"));
  fs::remove_all(dir);
}

TEST(SvgChart, TicksAreRoundNumbersCoveringTheRange) {
  EXPECT_EQ(sc::nice_ticks(0, 54.1), (std::vector<double>{0, 10, 20, 30, 40, 50}));
  const std::vector<double> t = sc::nice_ticks(-13.2, 13.2, 5);
  ASSERT_FALSE(t.empty());
  EXPECT_DOUBLE_EQ(t.front(), -10);
  EXPECT_DOUBLE_EQ(t.back(), 10);
  EXPECT_TRUE(sc::nice_ticks(1, 1).empty());
}

TEST(SvgChart, RefusesAnEmptyRangeAndBreaksLinesAtNaN) {
  sc::Chart chart;
  chart.id = "c";
  sc::ChartPanel panel;
  panel.y_label = "sigma";
  panel.y_max = panel.y_min;
  chart.panels = {panel};
  EXPECT_THROW(sc::render_svg(chart), std::invalid_argument);
  chart.panels.front().y_max = 1;
  chart.panels.front().series.push_back(
      {"a<b", "#000", "", true, false, {0, 0.5, 0.6, 1}, {0, std::nan(""), 0.5, 1}, {}});
  const std::string svg = sc::render_svg(chart);
  EXPECT_EQ(count(svg, "<polyline"), 1u);  // the single point before NaN makes no line
  EXPECT_NE(svg.find(">a&lt;b</text>"), std::string::npos);
}

}  // namespace
