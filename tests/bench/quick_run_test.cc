// Runs `csrbf-bench --quick` as a user does, so the tool cannot rot: every
// section must produce its files, the CSVs must be rectangular, and the
// figures must be sane (finite PSNR, the cost check passing).
#include <gtest/gtest.h>

#include <unistd.h>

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
                          "csrbf-bench --quick"})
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
