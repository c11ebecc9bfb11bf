// test_report.cpp - the report of a run (report.hpp and its parts): the drawing's
// pins reproduce the linkage model's cylinder lengths, the thinning keeps the
// peaks, the figures are PNGs of the right size with something drawn on them and
// depend on the run's model and columns, the Loads and Energy tables show the
// summary's numbers (a null as "–", an old summary with a note), report.html is
// self-contained, and `jibsim report` on a missing or corrupt directory says what
// is wrong and exits 3 without writing anything.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "jibsim/util/error.hpp"
#include "jibsim/io/scenario_toml.hpp"
#include "jibsim/report/report.hpp"
#include "jibsim/model/crane_pose.hpp"
#include "jibsim/model/linkage.hpp"
#include "jibsim/measures/columns.hpp"
#include "jibsim/measures/findings.hpp"
#include "jibsim/measures/paper_table.hpp"
#include "jibsim/model/scenario.hpp"
#include "jibsim/sim/simulator.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace jibsim;
using namespace jibsim::report;

namespace {

// the pins are built from the same triangles as (11) and (22): only rounding differs
constexpr double kPinTol = 1e-9;  // [m]

using jibsim::test::Outcome;
using jibsim::test::read_text;
using jibsim::test::write_text;

// ---------------------------------------------------------------------------------------
// a PNG reader just big enough for the figures: size from IHDR, pixels via zlib

struct Png {
  std::uint32_t width = 0, height = 0;
  int channels = 0;
  std::vector<unsigned char> pixels;  // rows of width * channels bytes, filters undone
};

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(static_cast<unsigned char>(s[at])) << 24) |
         (std::uint32_t(static_cast<unsigned char>(s[at + 1])) << 16) |
         (std::uint32_t(static_cast<unsigned char>(s[at + 2])) << 8) |
         std::uint32_t(static_cast<unsigned char>(s[at + 3]));
}

// false with a reason when the bytes are not an 8-bit non-interlaced PNG
bool decode_png(const std::string& bytes, Png& png, std::string& why) {
  if (bytes.size() < 33 || bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) {
    why = "no PNG signature";
    return false;
  }
  std::string idat;
  int depth = 0, colour = 0, interlace = 0;
  for (std::size_t pos = 8; pos + 12 <= bytes.size();) {
    const std::uint32_t len = be32(bytes, pos);
    const std::string type = bytes.substr(pos + 4, 4);
    if (pos + 12 + len > bytes.size()) break;
    if (type == "IHDR") {
      png.width = be32(bytes, pos + 8);
      png.height = be32(bytes, pos + 12);
      depth = static_cast<unsigned char>(bytes[pos + 16]);
      colour = static_cast<unsigned char>(bytes[pos + 17]);
      interlace = static_cast<unsigned char>(bytes[pos + 20]);
    } else if (type == "IDAT") {
      idat += bytes.substr(pos + 8, len);
    } else if (type == "IEND") {
      break;
    }
    pos += 12 + len;
  }
  const int channels = colour == 0 ? 1 : colour == 2 ? 3 : colour == 3 ? 1 : colour == 4 ? 2 : 4;
  if (depth != 8 || interlace != 0) {
    why = "not 8-bit non-interlaced";
    return false;
  }
  png.channels = channels;

  // inflate and undo the row filters
  const std::size_t stride = std::size_t(png.width) * channels;
  std::vector<unsigned char> raw((stride + 1) * png.height);
  uLongf raw_len = raw.size();
  if (uncompress(raw.data(), &raw_len, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) != Z_OK ||
      raw_len != raw.size()) {
    why = "image data does not inflate to the image size";
    return false;
  }
  png.pixels.assign(stride * png.height, 0);
  for (std::size_t y = 0; y < png.height; ++y) {
    const unsigned char filter = raw[y * (stride + 1)];
    const unsigned char* src = &raw[y * (stride + 1) + 1];
    unsigned char* row = &png.pixels[y * stride];
    const unsigned char* prev = y ? &png.pixels[(y - 1) * stride] : nullptr;
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= std::size_t(channels) ? row[x - channels] : 0;
      const int b = prev ? prev[x] : 0;
      const int c = prev && x >= std::size_t(channels) ? prev[x - channels] : 0;
      int v = src[x];
      if (filter == 1) v += a;
      if (filter == 2) v += b;
      if (filter == 3) v += (a + b) / 2;
      if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        v += (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
      }
      row[x] = static_cast<unsigned char>(v & 255);
    }
  }
  return true;
}

// the resolution a PNG declares in its pHYs chunk [1/in], 0 when it has none
double png_dpi(const std::string& bytes) {
  for (std::size_t pos = 8; pos + 12 <= bytes.size();) {
    const std::uint32_t length = be32(bytes, pos);
    if (bytes.compare(pos + 4, 4, "pHYs") == 0 && length == 9 && bytes[pos + 16] == 1 &&
        be32(bytes, pos + 8) == be32(bytes, pos + 12))
      return be32(bytes, pos + 8) * 0.0254;
    pos += 12 + length;
  }
  return 0.0;
}

// a figure of the report in DIR/figures: SVG, PDF and PNG, the PNG of the right size
// at 300 dpi and not blank (a few per cent of the pixels differ from the background,
// in many shades), the SVG of its size in points
void expect_figure_drawn(const fs::path& run, const std::string& id) {
  const fs::path png_path = run / "figures" / (id + ".png");
  const fs::path svg_path = run / "figures" / (id + ".svg");
  const fs::path pdf_path = run / "figures" / (id + ".pdf");
  ASSERT_TRUE(fs::exists(png_path)) << png_path;
  ASSERT_TRUE(fs::exists(svg_path)) << svg_path;
  ASSERT_TRUE(fs::exists(pdf_path)) << pdf_path;
  const std::string svg = read_text(svg_path);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find(fmt::format("viewBox=\"0 0 {} {}\"", kSvgWidth, kSvgHeight)), std::string::npos) << id;
  const std::string pdf = read_text(pdf_path);
  EXPECT_EQ(pdf.compare(0, 5, "%PDF-"), 0) << id;
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos) << id;
  // 3.5 in wide: one journal column, at 300 dpi
  EXPECT_EQ(kPngWidth, 1050);
  EXPECT_NEAR(png_dpi(read_text(png_path)), 300.0, 0.01) << id;

  Png png;
  std::string why;
  ASSERT_TRUE(decode_png(read_text(png_path), png, why)) << id << ": " << why;
  EXPECT_EQ(png.width, std::uint32_t(kPngWidth)) << id;
  EXPECT_EQ(png.height, std::uint32_t(kPngHeight)) << id;
  std::set<std::uint32_t> colours;
  std::size_t ink = 0;
  const std::size_t n = std::size_t(png.width) * png.height;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t key = 0;
    for (int c = 0; c < std::min(png.channels, 3); ++c) key = key << 8 | png.pixels[i * png.channels + c];
    colours.insert(key);
    const unsigned char* px = &png.pixels[i * png.channels];
    if (px[0] < 200 || px[std::min(png.channels, 3) - 1] < 200) ++ink;
  }
  const double share = double(ink) / double(n);
  EXPECT_GT(share, 0.01) << id << " looks blank";
  EXPECT_LT(share, 0.5) << id << " looks filled";
  EXPECT_GT(colours.size(), 20u) << id;
}

// ---------------------------------------------------------------------------------------
// reading the page: table cells, visible text

// the text of each cell of row `row` (0: the first of tbody) of the table `id`, tags removed
std::vector<std::string> table_row(const std::string& html, const std::string& id, std::size_t row) {
  std::vector<std::string> cells;
  std::size_t at = html.find("id=\"" + id + "\"");
  if (at == std::string::npos) return cells;
  at = html.find("<tbody>", at);
  for (std::size_t r = 0; r <= row && at != std::string::npos; ++r) at = html.find("<tr", at + 1);
  if (at == std::string::npos) return cells;
  const std::size_t end = html.find("</tr>", at);
  for (std::size_t c = html.find("<t", at + 3); c < end; c = html.find("<t", c + 1)) {
    const std::size_t open = html.find('>', c) + 1, close = html.find("</t", open);
    cells.push_back(std::regex_replace(html.substr(open, close - open), std::regex("<[^>]*>"), ""));
    c = close;
  }
  return cells;
}

// what a reader sees: the page without its scripts and inlined images (by hand:
// std::regex recurses per character and a page holds megabytes of them)
std::string visible_text(const std::string& html) {
  std::string t;
  for (std::size_t at = 0; at < html.size();) {
    const std::size_t script = html.find("<script", at), image = html.find("data:image/", at);
    const std::size_t next = std::min(script, image);
    t += html.substr(at, next - at);
    if (next == std::string::npos) break;
    at = next == script ? html.find("</script>", next) : html.find('"', next);
    if (at == std::string::npos) break;
  }
  return t;
}

// whether the text shows a non-finite number as "nan" or "inf"
bool shows_non_finite(const std::string& text) {
  return std::regex_search(text, std::regex("\\b(nan|inf|infinity)\\b", std::regex::icase));
}

// the CSV without the columns `drop`, as written before they existed
std::string without_columns(const std::string& csv, const std::set<std::string>& drop) {
  std::istringstream in(csv);
  std::string out, line;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (keep.empty())
      for (const std::string& head : cells) keep.push_back(!drop.count(head.substr(0, head.find('['))));
    std::string row;
    for (std::size_t c = 0; c < cells.size(); ++c)
      if (keep[c]) row += (row.empty() ? "" : ",") + cells[c];
    out += row + "\n";
  }
  return out;
}

std::vector<std::string> figure_ids(const std::vector<FigureSpec>& specs) {
  std::vector<std::string> ids;
  for (const FigureSpec& f : specs) ids.push_back(f.id);
  return ids;
}

// the figures of the report of the run in `dir`
std::vector<FigureSpec> figures_of(const fs::path& dir) {
  return report_figure_specs(read_run_outputs(dir.string()));
}

bool contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// ---------------------------------------------------------------------------------------
// the tool in a fresh directory

class ReportCli : public jibsim::test::DirectoryTest {
 protected:
  ReportCli() : DirectoryTest("jibsim_report_") {}

  // a short run of the paper's case in DIR/name
  fs::path short_run(const std::string& name, const std::string& extra = "") {
    const fs::path run = dir_ / name;
    const Outcome r = jibsim("run -o '" + run.string() + "' --set solver.t_end=2 " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return run;
  }

  static bool no_report_in(const fs::path& d) {
    return !fs::exists(d / "report.html") && !fs::exists(d / "figures" / "fig3_angles.png");
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------
// the drawing's pins

TEST(ReportPose, PinDistancesMatchTheLinkageModel) {
  const Crane crane;
  const LinkageGeometry& g = crane.linkage;
  int checked = 0;
  for (double alpha = -0.8; alpha <= 1.4; alpha += 0.05) {
    for (double gamma = -1.6; gamma <= 1.0; gamma += 0.02) {
      const Cylinder2Kinematics k2 = cylinder2_kinematics(g, gamma);
      if (k2.closing_margin <= 0.0) continue;
      const CranePose p = crane_pose(crane, alpha, alpha + gamma, 1.2, 0.3);
      ASSERT_TRUE(p.linkage_closes);
      // the cylinders: (11) and (22)
      EXPECT_NEAR(distance(p.A, p.B), cylinder1_kinematics(g, alpha).U1, kPinTol) << alpha;
      EXPECT_NEAR(distance(p.C, p.F), k2.U2, kPinTol) << alpha << " " << gamma;
      // every bar of the linkage has its length
      EXPECT_NEAR(distance(p.O, p.A), g.AO, kPinTol);
      EXPECT_NEAR(distance(p.O, p.B), g.OB, kPinTol);
      EXPECT_NEAR(distance(p.D, p.E), g.DE, kPinTol);
      EXPECT_NEAR(distance(p.E, p.G), g.EG, kPinTol);
      EXPECT_NEAR(distance(p.D, p.F), g.DF, kPinTol);
      EXPECT_NEAR(distance(p.F, p.G), g.FG, kPinTol);
      EXPECT_NEAR(distance(p.C, p.D), g.CD, kPinTol);
      EXPECT_NEAR(distance(p.D, p.G), k2.DG, kPinTol);
      EXPECT_NEAR(distance(p.O, p.E), crane.l1, kPinTol);
      EXPECT_NEAR(distance(p.tip, p.cargo), crane.l3, kPinTol);
      ++checked;
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(ReportPose, TipAndCargoMatchTheSimulation) {
  // a short run with the cargo swinging: the drawn tip and cargo are the simulated ones
  Scenario s = paper_scenario();
  s.solver.t_end = 1.5;
  s.solver.output_dt = 0.05;
  const SimulationResult r = simulate(s);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  double largest_nu = 0.0;
  for (const Sample& x : r.samples) {
    const CranePose p = crane_pose(s.crane, x.alpha, x.beta, x.u3, x.nu);
    EXPECT_NEAR(p.tip.x, x.tip_x, kPinTol);
    EXPECT_NEAR(p.tip.y, x.tip_y, kPinTol);
    EXPECT_NEAR(p.cargo.x, x.cargo_x, kPinTol);
    EXPECT_NEAR(p.cargo.y, x.cargo_y, kPinTol);
    EXPECT_NEAR(distance(p.A, p.B), x.u[0], kPinTol);
    EXPECT_NEAR(distance(p.C, p.F), x.u[1], kPinTol);
    largest_nu = std::max(largest_nu, std::abs(x.nu));
  }
  EXPECT_GT(largest_nu, 0.1);  // the check saw the rope swing
}

// ---------------------------------------------------------------------------------------
// thinning for display

TEST(ReportThinning, KeepsEndsAndExtremes) {
  const std::size_t n = 100001;
  std::vector<double> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = std::sin(i * 1e-3) + (i == 54321 ? 5.0 : 0.0);  // one narrow spike
    b[i] = std::cos(i * 3e-4);
  }
  const std::vector<std::size_t> keep = thin_for_plot({&a, &b}, 2000);
  EXPECT_LE(keep.size(), 2002u);
  EXPECT_EQ(keep.front(), 0u);
  EXPECT_EQ(keep.back(), n - 1);
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
  EXPECT_NE(std::find(keep.begin(), keep.end(), 54321u), keep.end()) << "the spike is kept";

  // short series are kept whole
  std::vector<double> c(50, 1.0);
  EXPECT_EQ(thin_for_plot({&c}, 2000).size(), 50u);
}

TEST(ReportThinning, AnimationFramesAreBoundedAndEven) {
  for (std::size_t rows : {1u, 2u, 1999u, 2000u, 2001u, 10001u, 1000001u}) {
    const std::vector<std::size_t> f = animation_frames(rows, 2000);
    ASSERT_FALSE(f.empty());
    EXPECT_LE(f.size(), 2000u) << rows;
    EXPECT_TRUE(std::adjacent_find(f.begin(), f.end(), std::greater_equal<>()) == f.end()) << rows;
    EXPECT_EQ(f.front(), 0u);
    EXPECT_EQ(f.back(), rows - 1);
    if (rows <= 2000) EXPECT_EQ(f.size(), rows);
  }
}

// ---------------------------------------------------------------------------------------
// reading the outputs back

TEST(ReportData, CorruptCsvIsAnInputError) {
  auto message = [](const std::string& text) {
    RunOutputs out;
    try {
      parse_trajectory_csv(text, "t.csv", out);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // the headers as the writer puts them, name[unit]
  auto unit_of = [](const std::string& name) {
    for (const Column& c : trajectory_columns())
      if (name == c.name) return std::string(c.unit);
    return std::string("?");
  };
  std::string header;
  for (const std::string& c : report_columns()) header += (header.empty() ? "" : ",") + c + "[" + unit_of(c) + "]";
  const std::string row0(report_columns().size() - 1, ',');
  std::string good_row = "0";
  for (std::size_t i = 1; i < report_columns().size(); ++i) good_row += ",1";

  EXPECT_NE(message("").find("no header"), std::string::npos);
  EXPECT_NE(message("time[s],alpha[rad]\n0,1\n").find("no column 'beta'"), std::string::npos);
  // a header without units (older files) or with another unit is refused, naming the convention
  EXPECT_NE(message("time,alpha\n0,1\n").find("not name[unit]"), std::string::npos);
  std::string wrong_unit = header;
  wrong_unit.replace(wrong_unit.find("p1[Pa]"), 6, "p1[MPa]");
  EXPECT_NE(message(wrong_unit + "\n" + good_row + "\n").find("the unit of p1 must be [Pa]"), std::string::npos);
  EXPECT_NE(message(header + "\n").find("no data rows"), std::string::npos);
  EXPECT_NE(message(header + "\n" + good_row + ",7\n").find("line 2"), std::string::npos);
  std::string bad = good_row;
  bad.replace(bad.size() - 1, 1, "x1");
  EXPECT_NE(message(header + "\n" + bad + "\n").find("not a number"), std::string::npos);
  EXPECT_NE(message(header + "\n" + good_row + "\n" + good_row + "\n").find("increase"), std::string::npos);
  EXPECT_NE(message(header + "\n" + good_row).find("cut short"), std::string::npos);
  EXPECT_EQ(message(header + "\n" + good_row + "\n"), "no error");
}

TEST(ReportData, EveryColumnOfTheVocabularyIsReadInItsUnitAndNoOther) {
  // beside the needed columns, every column find_column knows (any group's) is read, its
  // unit checked as the needed ones' are; a column it does not know is left out
  std::string header, row = "0";
  for (const std::string& c : report_columns()) {
    header += (header.empty() ? "" : ",") + c + "[" + find_column(c)->unit + "]";
    if (c != "time") row += ",1";
  }
  const std::vector<std::string> extra = {"bearing_axial_force", "machine_cg_x", "support_reaction_7",
                                          "compensator_drop2"};
  std::string with = header, with_row = row;
  for (const std::string& c : extra) with += "," + c + "[" + find_column(c)->unit + "]", with_row += ",2.5";
  RunOutputs out;
  parse_trajectory_csv(with + ",not_a_column[m]\n" + with_row + ",3\n", "t.csv", out);
  for (const std::string& c : extra) {
    ASSERT_TRUE(out.has_column(c)) << c;
    EXPECT_EQ(out.column(c), std::vector<double>{2.5}) << c;
  }
  EXPECT_FALSE(out.has_column("not_a_column"));
  // another unit on such a column is refused, naming the column and its unit
  RunOutputs refused;
  try {
    parse_trajectory_csv(header + ",bearing_axial_force[kN]\n" + row + ",1\n", "t.csv", refused);
    ADD_FAILURE() << "accepted bearing_axial_force[kN]";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the unit of bearing_axial_force must be [N]"), std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------
// the tool

TEST_F(ReportCli, FiguresArePngsOfTheRightSizeAndNotBlank) {
  const fs::path run = short_run("ok");
  const Outcome r = jibsim("report '" + run.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("report.html"), std::string::npos);

  for (const FigureSpec& f : figures_of(run))
    expect_figure_drawn(run, f.id);
}

// the sizes of the text a PDF sets [pt]: the scale of each text matrix (a 0 0 -a x y Tm)
// in its inflated content streams
std::vector<double> pdf_text_sizes(const std::string& pdf) {
  std::vector<double> sizes;
  const std::regex tm(R"(([0-9.]+) 0 0 -?[0-9.]+ [-0-9.]+ [-0-9.]+ Tm)");
  for (std::size_t at = 0; (at = pdf.find("stream\n", at)) != std::string::npos;) {
    at += 7;
    const std::size_t end = pdf.find("endstream", at);
    if (end == std::string::npos) break;
    z_stream z{};
    if (inflateInit(&z) != Z_OK) break;
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(pdf.data() + at));
    z.avail_in = static_cast<uInt>(end - at);
    std::string text;
    char buffer[1 << 14];
    int rc = Z_OK;
    while (rc == Z_OK) {
      z.next_out = reinterpret_cast<Bytef*>(buffer);
      z.avail_out = sizeof buffer;
      rc = inflate(&z, Z_NO_FLUSH);
      text.append(buffer, sizeof buffer - z.avail_out);
    }
    inflateEnd(&z);
    for (std::sregex_iterator m(text.begin(), text.end(), tm), none; m != none; ++m)
      sizes.push_back(std::stod((*m)[1]));
    at = end;
  }
  return sizes;
}

TEST_F(ReportCli, PdfTextHasTheSvgsSize) {
  // the text at its size in points in the PDF, as in the SVG: the tick labels and legend
  // at kFontPt, the titles at kTitleFontPt, a clipped jump's value a point smaller (the
  // cairo terminals take a font's points at 96 to the inch unless told)
  const fs::path run = short_run("pdf", "--report");
  for (const FigureSpec& f : figures_of(run)) {
    const std::vector<double> sizes = pdf_text_sizes(read_text(run / "figures" / (f.id + ".pdf")));
    EXPECT_FALSE(sizes.empty()) << f.id;
    for (const double size : sizes) {
      EXPECT_GE(size, kFontPt - 1 - 1e-3) << f.id;
      EXPECT_LE(size, kTitleFontPt + 1e-3) << f.id;
    }
  }
}

TEST_F(ReportCli, ReportHtmlIsSelfContained) {
  const fs::path run = short_run("html", "--report");
  const std::string html = read_text(run / "report.html");
  ASSERT_FALSE(html.empty());
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  EXPECT_NE(html.find("id=\"jibsim-data\""), std::string::npos);
  EXPECT_NE(html.find("paper-table"), std::string::npos);
  // one inlined image per figure
  std::size_t images = 0;
  for (std::size_t at = 0; (at = html.find("data:image/svg+xml;base64,", at)) != std::string::npos; ++at) ++images;
  EXPECT_EQ(images, figures_of(run).size());
  EXPECT_FALSE(shows_non_finite(visible_text(html)));
  for (const char* link : {"#animation", "#loads", "#energy", "#figures", "#paper", "#solver", "#scenario"})
    EXPECT_NE(html.find(std::string("href=\"") + link + "\""), std::string::npos) << link;
}

// ---------------------------------------------------------------------------------------
// the Loads and Energy sections

namespace {

// the summary's number in the table's units, formatted as the page does
std::string as_shown(const nlohmann::json& v, double scale = 1.0, int digits = 4) {
  return fmt::format("{:.{}g}", v.get<double>() * scale, digits);
}

}  // namespace

TEST_F(ReportCli, TheCycleTimeIsNamedByTheControlLaw) {
  // a controller's valves need not close: its cycle ends with the commanded move
  const std::string tip = (fs::path(JIBSIM_SOURCE_DIR) / "scenarios" / "paper2020_tip_control.toml").string();
  const fs::path tip_run = short_run("tip", "--report '" + tip + "'");
  ASSERT_TRUE(fs::exists(tip_run / "report.html"));
  const std::string tip_html = read_text(tip_run / "report.html");
  EXPECT_EQ(table_row(tip_html, "loads-cargo", 2)[0], "cycle time: the path's last point at t [s]");
  EXPECT_EQ(tip_html.find("all valves closed"), std::string::npos);
  const fs::path joint_run = short_run("joint", "--report '" + tip + "' --set control.law=joint --set 'control.path=[]'");
  EXPECT_EQ(table_row(read_text(joint_run / "report.html"), "loads-cargo", 2)[0],
            "cycle time: settled on the target from t [s]");
}

TEST_F(ReportCli, LoadsAndEnergyShowTheSummarysNumbers) {
  const fs::path run = short_run("sections", "--report");
  const std::string html = read_text(run / "report.html");
  const nlohmann::json summary = nlohmann::json::parse(read_text(run / "summary.json"));
  const nlohmann::json& M = summary["measures"];
  const nlohmann::json& E = summary["energy"];

  // cylinders: kN, MPa, the dynamic coefficient to two decimals
  for (std::size_t i = 0; i < 3; ++i) {
    const std::vector<std::string> row = table_row(html, "loads-cylinders", i);
    const std::string n = std::to_string(i + 1);
    ASSERT_EQ(row.size(), 8u) << i;
    EXPECT_EQ(row[1], as_shown(M["peak_force" + n], 1e-3)) << i;
    EXPECT_EQ(row[3], as_shown(M["peak_pressure" + n], 1e-6)) << i;
    EXPECT_EQ(row[5], as_shown(M["holding_force_before" + n], 1e-3)) << i;
    EXPECT_EQ(row[7], fmt::format("{:.2f}", M["dynamic_coefficient" + n].get<double>())) << i;
  }
  EXPECT_EQ(table_row(html, "loads-joints", 0)[1], as_shown(M["peak_reaction_O"], 1e-3));
  EXPECT_EQ(table_row(html, "loads-joints", 1)[3], as_shown(M["static_reaction_E"], 1e-3));
  EXPECT_EQ(table_row(html, "loads-rope", 0)[1], as_shown(M["min_rope_tension"], 1e-3));
  EXPECT_NE(html.find("id=\"rope-taut\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"rope-slack\""), std::string::npos);
  EXPECT_EQ(table_row(html, "loads-cargo", 0)[1],
            as_shown(M["largest_sway"]) + " / " + as_shown(M["largest_sway"], 180.0 / M_PI));
  EXPECT_EQ(table_row(html, "loads-cargo", 2)[0], "cycle time: all valves closed from t [s]");

  // energy per cylinder in kJ, the totals the sums of the cylinders
  double throttling = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::vector<std::string> row = table_row(html, "energy-table", i);
    ASSERT_EQ(row.size(), 11u) << i;
    EXPECT_EQ(row[1], as_shown(E["cylinders"][i]["supply_J"], 1e-3)) << i;
    EXPECT_EQ(row[10], as_shown(E["cylinders"][i]["work_J"], 1e-3)) << i;
    throttling += E["cylinders"][i]["throttling_J"].get<double>();
  }
  const std::vector<std::string> total = table_row(html, "energy-table", 3);
  ASSERT_EQ(total.size(), 11u);
  EXPECT_EQ(total[0], "total");
  EXPECT_EQ(total[3], fmt::format("{:.4g}", throttling * 1e-3));
  EXPECT_EQ(table_row(html, "energy-totals", 0)[1], as_shown(E["hydraulic_input_J"], 1e-3));
  const double share = 100.0 * E["dissipated_J"].get<double>() / E["hydraulic_input_J"].get<double>();
  EXPECT_EQ(table_row(html, "energy-totals", 2)[1], fmt::format("{:.3g}", share));
  EXPECT_GT(share, 50.0);  // the paper's case throttles most of the pump's energy

  // the balances as residual / scale: tiny, the account closes
  const double mechanical = E["mechanical_balance_residual_J"].get<double>() / E["work_J"].get<double>();
  const std::vector<std::string> balance = table_row(html, "energy-balance", 1);
  ASSERT_EQ(balance.size(), 5u);
  EXPECT_EQ(balance[4], fmt::format("{:.1e}", mechanical));
  EXPECT_LT(std::abs(std::stod(balance[4])), 1e-6);
  EXPECT_LT(std::abs(std::stod(table_row(html, "energy-balance", 0)[4])), 1e-9);
  EXPECT_FALSE(shows_non_finite(visible_text(html)));
}

TEST_F(ReportCli, NullValuesOldSummariesAndASlackRope) {
  const fs::path run = short_run("nulls");
  RunOutputs out = read_run_outputs(run.string());
  const std::vector<std::size_t> frames = animation_frames(out.rows, 20);
  auto page = [&] { return report_html(out, {}, frames, 0.0, 0.0); };

  ASSERT_TRUE(shows_non_finite("p = nan MPa, t = INF s"));  // the check below can fail

  // null values (NaN in the run) are "–", and their totals too
  out.summary["measures"].erase("peak_force1");
  out.summary["measures"].erase("dynamic_coefficient_O");
  out.summary["energy"]["cylinders"][1]["relief_J"] = nullptr;
  out.summary["energy"]["hydraulic_input_J"] = nullptr;
  std::string html = page();
  EXPECT_EQ(table_row(html, "loads-cylinders", 0)[1], "–");
  EXPECT_EQ(table_row(html, "loads-joints", 0)[4], "–");
  EXPECT_EQ(table_row(html, "energy-table", 1)[4], "–");
  EXPECT_EQ(table_row(html, "energy-table", 3)[4], "–");
  EXPECT_EQ(table_row(html, "energy-totals", 2)[1], "–");  // the share needs the input
  EXPECT_EQ(table_row(html, "energy-balance", 0)[4], "–");
  EXPECT_EQ(table_row(html, "energy-table", 0)[4], "0");  // the others are still numbers
  EXPECT_FALSE(shows_non_finite(visible_text(html)));

  // a rope that went slack is flagged
  out.summary["measures"]["min_rope_tension"] = -120.0;
  out.summary["measures"]["t_rope_slack"] = 1.25;
  html = page();
  EXPECT_NE(html.find("id=\"rope-slack\""), std::string::npos);
  EXPECT_NE(html.find("went slack</strong> at t = 1.25 s"), std::string::npos);
  EXPECT_EQ(table_row(html, "loads-rope", 2)[1], "1.25");

  // a summary from before the energy account (and the measures) renders with notes
  out.summary.erase("energy");
  out.summary.erase("measures");
  html = page();
  EXPECT_NE(html.find("id=\"energy-none\""), std::string::npos);
  EXPECT_NE(html.find("id=\"loads-none\""), std::string::npos);
  EXPECT_EQ(html.find("id=\"energy-table\""), std::string::npos);
  EXPECT_NE(html.find("id=\"paper-table\""), std::string::npos);
  EXPECT_FALSE(shows_non_finite(visible_text(html)));
}

// ---------------------------------------------------------------------------------------
// the figures depend on the run

TEST_F(ReportCli, PaperModelHasTheEnergyFigureAndNoChambers) {
  const fs::path run = short_run("paper", "--report");
  const std::vector<std::string> ids = figure_ids(figures_of(run));
  EXPECT_TRUE(contains(ids, "energy"));
  EXPECT_FALSE(contains(ids, "chamber_pressures"));
  EXPECT_FALSE(contains(ids, "valve_flows"));
  // every figure but the tip law's (open loop: no commanded tip), the slewing crane's and
  // the compressible model's two
  std::vector<std::string> expected;
  for (const FigureSpec& f : all_figure_specs()) {
    if (f.tip_law_only || f.group != ColumnGroup::planar) EXPECT_FALSE(contains(ids, f.id)) << f.id;
    if (!f.tip_law_only && f.group == ColumnGroup::planar && f.model.empty()) expected.push_back(f.id);
  }
  EXPECT_EQ(ids, expected);
  // Fig. 6's axis from the motion: the jump to pn at t = 0 (a valve instant) is off it
  const std::string fig6 = read_text(run / "figures" / "fig6_pressures.svg");
  EXPECT_NE(fig6.find("clipped jump"), std::string::npos);
  EXPECT_NE(fig6.find(">20 MPa<"), std::string::npos);
  EXPECT_FALSE(fs::exists(run / "figures" / "chamber_pressures.png"));
  const std::string html = read_text(run / "report.html");
  EXPECT_NE(html.find("data-fig=\"energy\""), std::string::npos);
  EXPECT_EQ(html.find("data-fig=\"chamber_pressures\""), std::string::npos);
}

TEST_F(ReportCli, TipLawRunHasTheCommandedTipPathAndItsError) {
  // the tip along a short line from the start pose (docs/CONTROL.md)
  const fs::path run = short_run("tip", "--report --set control.law='\"tip\"' "
                                        "--set control.path='[[0.0, 4.9084, -3.9782], [1.0, 5.1, -3.9]]'");
  const std::vector<std::string> ids = figure_ids(figures_of(run));
  // every figure of the tip law (the flag says which), and the crane's page data
  // carries the commanded tip for the drawing
  std::vector<std::string> tip_only;
  for (const FigureSpec& f : all_figure_specs())
    if (f.tip_law_only) tip_only.push_back(f.id);
  ASSERT_FALSE(tip_only.empty());
  const std::string html = read_text(run / "report.html");
  for (const std::string& id : tip_only) {
    EXPECT_TRUE(contains(ids, id)) << id;
    expect_figure_drawn(run, id);
    EXPECT_NE(html.find("data-fig=\"" + id + "\""), std::string::npos) << id;
  }
  EXPECT_NE(html.find("\"tip_command\":["), std::string::npos);
  EXPECT_NE(html.find("id=\"tip-path\""), std::string::npos);
  EXPECT_FALSE(shows_non_finite(visible_text(html)));
}

TEST_F(ReportCli, SlewingRunHasTheSlewingCranesFigures) {
  // the column turning while the cargo swings (docs/MODEL.md Part III): every figure
  // of a planar run of the paper's model, then the slewing crane's
  const fs::path run = short_run("slewing", "--report --set 'slewing.spool=[[0.0, 0.0], [0.2, 0.6]]'");
  const std::vector<std::string> ids = figure_ids(figures_of(run));
  std::vector<std::string> expected, slewing_only;
  for (const FigureSpec& f : all_figure_specs()) {
    if (!f.tip_law_only && f.model.empty() &&
        (f.group == ColumnGroup::planar || f.group == ColumnGroup::slewing))
      expected.push_back(f.id);
    if (f.group == ColumnGroup::slewing) slewing_only.push_back(f.id);
  }
  EXPECT_EQ(ids, expected);
  ASSERT_EQ(slewing_only.size(), 5u);
  const std::string html = read_text(run / "report.html");
  for (const std::string& id : slewing_only) {
    expect_figure_drawn(run, id);
    EXPECT_NE(html.find("data-fig=\"" + id + "\""), std::string::npos) << id;
  }
  // the torque and the moments in kN m; the top view's origin is the slewing axis
  EXPECT_NE(read_text(run / "figures" / "slewing_torque.svg").find("kN m"), std::string::npos);
  EXPECT_NE(read_text(run / "figures" / "top_path.svg").find("slewing axis"), std::string::npos);
  EXPECT_EQ(read_text(run / "figures" / "top_path.svg").find("pivot O"), std::string::npos);
  EXPECT_FALSE(shows_non_finite(visible_text(html)));
}

TEST_F(ReportCli, AVehicleAndALoadSensingPumpHaveTheirFigures) {
  // each feature's figures for the run that has it (run_has_group), the others' not
  const auto shipped = [](const char* name) {
    return "'" + (fs::path(JIBSIM_SOURCE_DIR) / "scenarios" / name).string() + "' --report";
  };
  const struct {
    const char* scenario;
    ColumnGroup group;
  } cases[] = {{"paper2020_stability.toml", ColumnGroup::vehicle},
               {"paper2020_load_sensing.toml", ColumnGroup::load_sensing}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.scenario);
    const fs::path run = short_run(c.scenario, shipped(c.scenario));
    const std::vector<std::string> ids = figure_ids(figures_of(run));
    int drawn = 0;
    for (const FigureSpec& f : all_figure_specs()) {
      if (f.group == c.group) {
        EXPECT_TRUE(contains(ids, f.id)) << f.id;
        expect_figure_drawn(run, f.id);
        ++drawn;
      } else if (f.group != ColumnGroup::planar && f.group != ColumnGroup::slewing) {
        EXPECT_FALSE(contains(ids, f.id)) << f.id;
      }
    }
    EXPECT_GE(drawn, 1);
    EXPECT_FALSE(shows_non_finite(visible_text(read_text(run / "report.html"))));
  }
}

// the page data of a report (the JSON the script reads)
nlohmann::json page_data_of(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"jibsim-data\">";
  const std::size_t a = html.find(open), b = html.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

TEST_F(ReportCli, AVehiclesTopViewDrawsTheSupportPolygonAndThePathOfTheCentreOfGravity) {
  // the shipped stability scenario: vehicle_top in the world frame of top_path, the
  // polygon of the scenario's supports numbered from 0, the machine's centre of gravity
  // over the run, the slewing axis; the figures' cursors follow their own paths
  const fs::path src = fs::path(JIBSIM_SOURCE_DIR) / "scenarios" / "paper2020_stability.toml";
  const fs::path run = short_run("stability", "'" + src.string() + "' --report");
  const RunOutputs outputs = read_run_outputs(run.string());
  const Scenario s = io::load_scenario_file(src.string());
  ASSERT_EQ(outputs.supports.size(), s.vehicle.supports.size());
  for (std::size_t k = 0; k < s.vehicle.supports.size(); ++k) {
    EXPECT_EQ(outputs.supports[k][0], s.vehicle.supports[k].x()) << k;
    EXPECT_EQ(outputs.supports[k][1], s.vehicle.supports[k].y()) << k;
  }
  ASSERT_TRUE(contains(figure_ids(figures_of(run)), "vehicle_top"));
  expect_figure_drawn(run, "vehicle_top");
  const std::string svg = read_text(run / "figures" / "vehicle_top.svg");
  for (const char* text : {"supports", "machine's cg", "slewing axis", "y, world [m]"})
    EXPECT_NE(svg.find(text), std::string::npos) << text;
  for (std::size_t k = 0; k < s.vehicle.supports.size(); ++k)
    EXPECT_NE(svg.find(">" + std::to_string(k) + "</text>"), std::string::npos) << "support " << k;
  // the cursors: top_path's at the cargo's world x, y, vehicle_top's at the centre of gravity
  const nlohmann::json data = page_data_of(read_text(run / "report.html"));
  const std::vector<std::size_t> frames = animation_frames(outputs.rows, data["frames"]["time"].size());
  int paths = 0;
  for (const nlohmann::json& f : data["figures"]) {
    if (f["kind"] != "path") continue;
    const FigureSpec* spec = nullptr;
    for (const FigureSpec& g : all_figure_specs())
      if (g.id == f["id"]) spec = &g;
    ASSERT_TRUE(spec);
    const std::vector<double>& x = outputs.column(spec->series[0].column);
    const std::vector<double>& y = outputs.column(spec->series[1].column);
    ASSERT_EQ(f["cursor"].size(), 2 * frames.size()) << f["id"];
    for (const std::size_t k : {std::size_t{0}, frames.size() / 2, frames.size() - 1}) {
      EXPECT_NEAR(f["cursor"][2 * k].get<double>(), x[frames[k]], 1e-6 * (1.0 + std::abs(x[frames[k]]))) << f["id"];
      EXPECT_NEAR(f["cursor"][2 * k + 1].get<double>(), y[frames[k]], 1e-6 * (1.0 + std::abs(y[frames[k]])))
          << f["id"];
    }
    ++paths;
  }
  EXPECT_EQ(paths, 3);  // cargo_path, top_path, vehicle_top
}

TEST_F(ReportCli, AMachineThatTipsSaysSoInRedAtTheTopOfTheReportAndInThePrintout) {
  // a light vehicle with its centre of gravity forward: the margin falls below 1
  const fs::path src = fs::path(JIBSIM_SOURCE_DIR) / "scenarios" / "paper2020_stability.toml";
  const fs::path run = dir_ / "tips";
  const Outcome r = jibsim("run '" + src.string() + "' -o '" + run.string() +
                           "' --report --set solver.t_end=4 --set vehicle.mass=400 --set 'vehicle.cg=[0.3, 0.0, -1.1]'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(read_text(run / "summary.json"));
  const double margin = summary["measures"]["smallest_stability_margin"].get<double>();
  ASSERT_LT(margin, 1.0);
  // the printout: not physical, the machine tips, first of what it shows
  EXPECT_LT(r.out.find("jibsim: physical: NO"), r.out.find("completed at"));
  EXPECT_NE(r.out.find(fmt::format("the machine tips: its stability margin falls to {:.4g}", margin)),
            std::string::npos)
      << r.out;
  // the report: the tipping first, in the red of .status.tips, then the rest of the status
  const std::string html = read_text(run / "report.html");
  const std::size_t tips = html.find("<p class=\"status tips\" id=\"tips\"><strong>The machine tips</strong>");
  ASSERT_NE(tips, std::string::npos);
  EXPECT_NE(html.find(fmt::format("falls to {:.4g}", margin), tips), std::string::npos);
  EXPECT_LT(tips, html.find("id=\"physical\""));
  EXPECT_LT(tips, html.find("id=\"status\""));
  EXPECT_NE(html.find(".status.tips { background: #fde0e0; color: var(--tips); }"), std::string::npos);
  EXPECT_NE(html.find("--tips: #c00000;"), std::string::npos);
  // a run that stands has no such line
  const fs::path stands = short_run("stands", "'" + src.string() + "' --report");
  EXPECT_EQ(read_text(stands / "report.html").find("id=\"tips\""), std::string::npos);
}

TEST_F(ReportCli, CompressibleModelHasTheChamberFigures) {
  const fs::path run = short_run("compressible", "--report --set hydraulics.model='\"compressible\"'");
  const std::vector<std::string> ids = figure_ids(figures_of(run));
  std::vector<std::string> all_but_tip;
  for (const FigureSpec& f : all_figure_specs())
    if (!f.tip_law_only && f.group == ColumnGroup::planar) all_but_tip.push_back(f.id);
  EXPECT_EQ(ids, all_but_tip);
  const std::string html = read_text(run / "report.html");
  for (const char* id : {"chamber_pressures", "valve_flows", "energy"}) {
    expect_figure_drawn(run, id);
    // in the page, with a plot area for the cursor
    EXPECT_NE(html.find(std::string("data-fig=\"") + id + "\""), std::string::npos) << id;
    EXPECT_NE(html.find(std::string("{\"id\":\"") + id + "\",\"kind\":\"time\""), std::string::npos) << id;
  }
  EXPECT_FALSE(shows_non_finite(visible_text(html)));
  // the chambers table, and the warning of the summary: without entrained air the
  // telescope's cap side falls below vacuum early in the paper's case
  const nlohmann::json summary = nlohmann::json::parse(read_text(run / "summary.json"));
  ASSERT_EQ(summary["warnings"].size(), 1u);
  EXPECT_NE(html.find("id=\"loads-chambers\""), std::string::npos);
  EXPECT_NE(html.find("<strong>Warning</strong>: chamber A of cylinder 3 falls to"), std::string::npos);
  // the run's status as physics, first: before the run's own status line
  const std::size_t not_physical = html.find("id=\"physical\"><strong>Not physical</strong>");
  ASSERT_NE(not_physical, std::string::npos);
  EXPECT_LT(not_physical, html.find("id=\"status\""));
  EXPECT_FALSE(summary["physical"].get<bool>());
  const double min_pa3 = summary["measures"]["min_pA3"].get<double>();
  EXPECT_LT(min_pa3, kVacuumGauge);
  EXPECT_NE(html.find(fmt::format("<span class=\"below-vacuum\" title=\"below absolute vacuum\">⚠ {:.4g}</span>",
                                  min_pa3 * 1e-6)),
            std::string::npos);
  EXPECT_NE(html.find("id=\"below-vacuum\""), std::string::npos);
  // with 0.5 % air none
  const fs::path wet =
      short_run("air", "--report --set hydraulics.model='\"compressible\"' --set hydraulics.air_fraction=0.005");
  EXPECT_EQ(read_text(wet / "report.html").find("<strong>Warning</strong>"), std::string::npos);
  EXPECT_NE(read_text(wet / "report.html").find("id=\"physical\"><strong>Physical</strong>"), std::string::npos);
}

TEST_F(ReportCli, AChamberBelowVacuumIsMarkedInThePapersModelToo) {
  // the paper's case: the telescope's working chamber goes below absolute vacuum as
  // the motion starts (its p3 pulls), which the chambers table marks and names
  const fs::path run = short_run("vacuum", "--report");
  const nlohmann::json summary = nlohmann::json::parse(read_text(run / "summary.json"));
  const double min_pa3 = summary["measures"]["min_pA3"].get<double>();
  ASSERT_LT(min_pa3, kVacuumGauge);
  const std::string html = read_text(run / "report.html");
  EXPECT_NE(html.find(fmt::format("⚠ {:.4g}</span>", min_pa3 * 1e-6)), std::string::npos);
  const std::size_t flag = html.find("id=\"below-vacuum\"");
  ASSERT_NE(flag, std::string::npos);
  EXPECT_NE(html.find("chamber A of cylinder 3, telescope", flag), std::string::npos);
  // the other chambers stay above it: one mark in the table
  std::size_t marks = 0;
  for (std::size_t at = 0; (at = html.find("class=\"below-vacuum\"", at)) != std::string::npos; ++at) ++marks;
  EXPECT_EQ(marks, 1u);
}

TEST_F(ReportCli, OldOutputsWithoutEnergyStillGetAReport) {
  // the outputs of a jibsim from before the energy account: no columns, no section
  const fs::path run = short_run("old");
  write_text(run / "trajectory.csv",
             without_columns(read_text(run / "trajectory.csv"), {"energy_supplied", "energy_dissipated"}));
  nlohmann::json summary = nlohmann::json::parse(read_text(run / "summary.json"));
  summary.erase("energy");
  write_text(run / "summary.json", summary.dump(2));

  const Outcome r = jibsim("report '" + run.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> ids = figure_ids(figures_of(run));
  EXPECT_FALSE(contains(ids, "energy"));
  EXPECT_TRUE(contains(ids, "fig6_pressures"));
  EXPECT_FALSE(fs::exists(run / "figures" / "energy.png"));
  const std::string html = read_text(run / "report.html");
  EXPECT_NE(html.find("has no energy account"), std::string::npos);
  EXPECT_NE(html.find("id=\"loads-cylinders\""), std::string::npos);
}

TEST_F(ReportCli, MissingDirectoryIsExit3) {
  const Outcome r = jibsim("report '" + (dir_ / "nowhere").string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("no such directory"), std::string::npos) << r.err;
}

TEST_F(ReportCli, DirectoryWithoutOutputsIsExit3) {
  fs::create_directories(dir_ / "empty");
  const Outcome r = jibsim("report '" + (dir_ / "empty").string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("summary.json: missing"), std::string::npos) << r.err;
  EXPECT_TRUE(no_report_in(dir_ / "empty"));
}

TEST_F(ReportCli, CorruptFilesAreExit3AndWriteNothing) {
  const fs::path run = short_run("corrupt");
  const std::string csv = read_text(run / "trajectory.csv");
  const std::string json = read_text(run / "summary.json");

  // a summary that is not JSON
  write_text(run / "summary.json", json.substr(0, json.size() / 2));
  Outcome r = jibsim("report '" + run.string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
  EXPECT_TRUE(no_report_in(run));
  write_text(run / "summary.json", json);

  // a CSV cut in the middle of a row
  write_text(run / "trajectory.csv", csv.substr(0, csv.size() / 2 + 7));
  r = jibsim("report '" + run.string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("trajectory.csv: line"), std::string::npos) << r.err;
  EXPECT_TRUE(no_report_in(run));

  // a CSV that is not one
  write_text(run / "trajectory.csv", "\x89PNG garbage\n\x01\x02\n");
  r = jibsim("report '" + run.string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("not name[unit]"), std::string::npos) << r.err;
  EXPECT_TRUE(no_report_in(run));

  // a scenario without its geometry
  write_text(run / "trajectory.csv", csv);
  write_text(run / "summary.json", R"({"scenario": {"name": "x"}, "status": {}, "solver": {}, "paper_table": []})");
  r = jibsim("report '" + run.string() + "'");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("scenario.crane.l1"), std::string::npos) << r.err;
  EXPECT_TRUE(no_report_in(run));
}

TEST_F(ReportCli, MissingGnuplotIsAClearError) {
  const fs::path run = short_run("nognuplot");
  const Outcome r = jibsim("report '" + run.string() + "'", "JIBSIM_GNUPLOT=/nonexistent/gnuplot");
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("gnuplot-nox"), std::string::npos) << r.err;
  EXPECT_TRUE(no_report_in(run));
  // and its temporary directory is gone
  for (const auto& e : fs::directory_iterator(run))
    EXPECT_EQ(e.path().filename().string().find(".figures.tmp"), std::string::npos);
}

TEST_F(ReportCli, EarlyEndedRunStillGetsAReport) {
  // a run stopped at the toggle position: exit 4, and the report says why
  const fs::path run = dir_ / "early";
  const Outcome r = jibsim("run -o '" + run.string() + "' --report --set solver.t_end=30");
  ASSERT_EQ(r.code, 4) << r.out << r.err;
  const std::string html = read_text(run / "report.html");
  EXPECT_NE(html.find("Ended early"), std::string::npos);
  EXPECT_TRUE(fs::exists(run / "figures" / "fig6_pressures.png"));
}
