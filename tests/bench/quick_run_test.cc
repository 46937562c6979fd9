// Runs `csrbf-bench --quick` as a user does, so the tool cannot rot: every
// section must produce its files, the CSVs must be rectangular, and the
// figures must be sane (finite PSNR, the cost check passing).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/bench/xml_check.h"

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Simple CSV split (the quick run writes no quoted fields except in notes).
std::vector<std::vector<std::string>> Rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool q = false;
    for (char c : line) {
      if (c == '"') q = !q;
      else if (c == ',' && !q) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += c;
      }
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// One test, not one per check: ctest runs every discovered test in its own
// process, and the run takes several seconds.
TEST(QuickRun, WritesEveryArtefact) {
  const std::string dir = std::filesystem::temp_directory_path().string() +
                          "/csrbf_bench_quick_" + std::to_string(getpid());
  const std::string cmd = std::string(CSRBF_BENCH) + " --quick -o " + dir + " 2>" + dir + ".log";
  const int status = std::system(cmd.c_str());
  ASSERT_EQ(status, 0) << Slurp(dir + ".log");
  {
    SCOPED_TRACE("ExitsCleanlyAndWritesTheReport");
    const std::string md = Slurp(dir + "/BENCHMARKS.md");
    for (const char* h : {"Figure 1", "Figure 3", "Figure 4", "Figure 6", "Timings",
                          "Coefficient coders", "Reconstructions", "Scaling", "Encoder defaults",
                           "Predicted coefficients",
                           "csrbf-bench --quick", "Corpus: our defaults",
                           "Rate-distortion against the Draco-mesh frontier"})
      EXPECT_NE(md.find(h), std::string::npos) << h;
    EXPECT_FALSE(std::filesystem::exists(dir + "/scratch"));
  }
  {
    SCOPED_TRACE("CsvFilesAreRectangular");
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() != ".csv") continue;
      ++n;
      const auto rows = Rows(Slurp(e.path().string()));
      ASSERT_GE(rows.size(), 2u) << e.path();
      for (const auto& r : rows) EXPECT_EQ(r.size(), rows[0].size()) << e.path();
    }
    EXPECT_GE(n, 8);
  }
  {
    SCOPED_TRACE("SvgPlotsAreWellFormed");
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() != ".svg") continue;
      ++n;
      std::vector<csrbf::bench::test::XmlElement> els;
      EXPECT_EQ(csrbf::bench::test::CheckXml(Slurp(e.path().string()), &els), "") << e.path();
    }
    EXPECT_GE(n, 5);
  }
  {
    SCOPED_TRACE("KernelFigureHasFinitePsnrForEveryKernel");
    const auto rows = Rows(Slurp(dir + "/fig1_kernels_torus-3000.csv"));
    ASSERT_EQ(rows[0][2], "psnr_db");
    ASSERT_EQ(rows.size(), 1u + 4 * 3);
    for (size_t i = 1; i < rows.size(); ++i) {
      const double psnr = std::atof(rows[i][2].c_str());
      EXPECT_TRUE(psnr > 20 && psnr < 200) << rows[i][0] << " " << rows[i][1] << ": " << rows[i][2];
    }
  }
  {
    SCOPED_TRACE("CostMaximumIsTheNextRemoval");
    const auto rows = Rows(Slurp(dir + "/fig3_cost_summary_torus-3000.csv"));
    ASSERT_EQ(rows.size(), 4u);
    for (size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].back(), "yes") << rows[i][0];
  }
  {
    // Two generated shapes at two sizes; every method measured with every
    // metric (quadric decimation only where VTK is built in), the random
    // subsets with the quick run's two seeds.
    SCOPED_TRACE("CorpusHasEveryMethodWithFiniteExactFigures");
    const auto summary = Rows(Slurp(dir + "/corpus_summary.csv"));
    EXPECT_EQ(summary.size(), 1u + 2 * 2);
    ASSERT_EQ(summary[0][8], "ours - random (paper)");
    for (const char* shape : {"adaptive", "cad"}) {
      const auto rows = Rows(Slurp(dir + "/corpus_" + std::string(shape) + ".csv"));
      ASSERT_EQ(rows.size(), 1u + 4 * 2) << shape;
      // Per size: ours, seed 1, seed 2, decimation. The summary compares
      // ours with the random subsets' median, of two seeds their mean.
      for (size_t at = 1; at + 3 < rows.size(); at += 4) {
        ASSERT_EQ(rows[at][0], "ours");
        ASSERT_EQ(rows[at + 1][0], "uniform random (seed 1)");
        ASSERT_EQ(rows[at + 2][0], "uniform random (seed 2)");
        EXPECT_NE(rows[at + 1][5], rows[at + 2][5]) << "two seeds, two subsets";
        const double median =
            0.5 * (std::atof(rows[at + 1][5].c_str()) + std::atof(rows[at + 2][5].c_str()));
        const auto row = std::find_if(summary.begin(), summary.end(), [&](const auto& r) {
          return r[0] == shape && r[2] == rows[at][1];
        });
        ASSERT_NE(row, summary.end()) << shape << " " << rows[at][1];
        EXPECT_NEAR(std::atof((*row)[8].c_str()), std::atof(rows[at][5].c_str()) - median, 0.02);
        EXPECT_NE((*row)[5].find("2 seeds"), std::string::npos) << (*row)[5];
      }
      ASSERT_EQ(rows[0][5], "paper_psnr_db");
      ASSERT_EQ(rows[0][6], "fwd_rms_psnr_db");
      ASSERT_EQ(rows[0][8], "rev_rms_psnr_db");
      for (size_t i = 1; i < rows.size(); ++i) {
        if (rows[i][0] == "quadric decimation" && rows[i][3].rfind("failed", 0) == 0) continue;
        for (int col : {5, 6, 8}) {
          const double db = std::atof(rows[i][col].c_str());
          EXPECT_TRUE(db > 20 && db < 200) << shape << " " << rows[i][0] << " col " << col << ": "
                                           << rows[i][col];
        }
        EXPECT_GE(std::atoi(rows[i][12].c_str()), 1) << "components";
      }
    }
  }
  {
    SCOPED_TRACE("RateSectionHasTheRatioTableAndAPlotPerModel");
    const auto ratio = Rows(Slurp(dir + "/rd_ratio.csv"));
    ASSERT_EQ(ratio.size(), 1u + 2 * 2);
    EXPECT_EQ(ratio[0][6], "ours_over_draco");
    const bool have_draco = std::system("command -v draco_encoder >/dev/null 2>&1") == 0;
    for (const char* shape : {"adaptive", "cad"}) {
      EXPECT_TRUE(std::filesystem::exists(dir + "/rd_" + std::string(shape) + ".svg")) << shape;
      const auto rows = Rows(Slurp(dir + "/rd_" + std::string(shape) + ".csv"));
      int draco = 0;
      for (const auto& r : rows) draco += r[0] == "Draco mesh";
      if (have_draco) {
        EXPECT_GE(draco, 1) << shape;  // at least the full mesh
      }
    }
  }
  {
    SCOPED_TRACE("RendersArePngs");
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      if (e.path().extension() != ".png") continue;
      ++n;
      EXPECT_EQ(Slurp(e.path().string()).substr(1, 3), "PNG");
    }
    EXPECT_GE(n, 2);
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::remove(dir + ".log", ec);
}

}  // namespace
