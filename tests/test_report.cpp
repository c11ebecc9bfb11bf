// test_report.cpp - the report of a run (report.hpp and its parts): the drawing's
// pins reproduce the linkage model's cylinder lengths, the thinning keeps the
// peaks, the figures are PNGs of the right size with something drawn on them,
// report.html is self-contained, and `jibsim report` on a missing or corrupt
// directory says what is wrong and exits 3 without writing anything.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "jibsim/error.hpp"
#include "jibsim/io/report.hpp"
#include "jibsim/io/report_pose.hpp"
#include "jibsim/linkage.hpp"
#include "jibsim/scenario.hpp"
#include "jibsim/simulate.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace jibsim;
using namespace jibsim::io;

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
  std::string header;
  for (const std::string& c : report_columns()) header += (header.empty() ? "" : ",") + c;
  const std::string row0(report_columns().size() - 1, ',');
  std::string good_row = "0";
  for (std::size_t i = 1; i < report_columns().size(); ++i) good_row += ",1";

  EXPECT_NE(message("").find("no header"), std::string::npos);
  EXPECT_NE(message("time,alpha\n0,1\n").find("no column 'beta'"), std::string::npos);
  EXPECT_NE(message(header + "\n").find("no data rows"), std::string::npos);
  EXPECT_NE(message(header + "\n" + good_row + ",7\n").find("line 2"), std::string::npos);
  std::string bad = good_row;
  bad.replace(bad.size() - 1, 1, "x1");
  EXPECT_NE(message(header + "\n" + bad + "\n").find("not a number"), std::string::npos);
  EXPECT_NE(message(header + "\n" + good_row + "\n" + good_row + "\n").find("increase"), std::string::npos);
  EXPECT_NE(message(header + "\n" + good_row).find("cut short"), std::string::npos);
  EXPECT_EQ(message(header + "\n" + good_row + "\n"), "no error");
}

// ---------------------------------------------------------------------------------------
// the tool

TEST_F(ReportCli, FiguresArePngsOfTheRightSizeAndNotBlank) {
  const fs::path run = short_run("ok");
  const Outcome r = jibsim("report '" + run.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("report.html"), std::string::npos);

  for (const FigureSpec& f : report_figure_specs(read_run_outputs(run.string()))) {
    const fs::path png_path = run / "figures" / (f.id + ".png");
    const fs::path svg_path = run / "figures" / (f.id + ".svg");
    ASSERT_TRUE(fs::exists(png_path)) << png_path;
    ASSERT_TRUE(fs::exists(svg_path)) << svg_path;
    EXPECT_NE(read_text(svg_path).find("<svg"), std::string::npos);

    Png png;
    std::string why;
    ASSERT_TRUE(decode_png(read_text(png_path), png, why)) << f.id << ": " << why;
    EXPECT_EQ(png.width, std::uint32_t(kPngWidth)) << f.id;
    EXPECT_EQ(png.height, std::uint32_t(kPngHeight)) << f.id;

    // not blank: a few per cent of the pixels differ from the background, in many shades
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
    EXPECT_GT(share, 0.01) << f.id << " looks blank";
    EXPECT_LT(share, 0.5) << f.id << " looks filled";
    EXPECT_GT(colours.size(), 20u) << f.id;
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
  EXPECT_EQ(images, report_figure_specs(read_run_outputs(run.string())).size());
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
  EXPECT_NE(r.err.find("no column"), std::string::npos) << r.err;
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
