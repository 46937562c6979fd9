// Where csrbf-bench's results go: every Table as DIR/<id>.csv, every plot as
// DIR/<id>.svg, each section's Markdown as DIR/<section>.md, and the whole
// report as DIR/BENCHMARKS.md (links relative to DIR). Files are written as
// soon as they are added, so an interrupted run keeps what it finished.
#ifndef CSRBF_TOOLS_BENCH_REPORT_H_
#define CSRBF_TOOLS_BENCH_REPORT_H_

#include <string>
#include <vector>

#include "csrbf/status.h"
#include "tools/bench/svg_plot.h"
#include "tools/bench/table.h"

namespace csrbf::bench {

class Report {
 public:
  explicit Report(std::string dir) : dir_(std::move(dir)) {}

  // Starts a section: "## title" in the report, fragment DIR/<id>.md.
  void BeginSection(const std::string& id, const std::string& title);
  // Markdown text (a paragraph; a blank line is added after it).
  void Text(const std::string& markdown);
  // Writes DIR/<table.id>.csv and adds the table with a link to the CSV.
  Status AddTable(const Table& table);
  // Renders and writes DIR/<id>.svg and embeds it.
  Status AddPlot(const std::string& id, SvgPlot& plot);
  // Embeds a file already in DIR (e.g. a PNG).
  void AddImage(const std::string& file, const std::string& alt);
  // Writes the current section's fragment (also done by BeginSection/Finish).
  Status FlushSection();

  // Writes DIR/BENCHMARKS.md: `preamble` then every section.
  Status Finish(const std::string& preamble);

  const std::string& dir() const { return dir_; }
  std::string Path(const std::string& file) const { return dir_ + "/" + file; }
  const std::string& markdown() const { return all_; }

 private:
  std::string dir_;
  std::string section_id_, section_;
  std::string all_;
};

// Writes `text` to `path` (replacing it). kIoError naming the path.
Status WriteTextFile(const std::string& path, const std::string& text);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_REPORT_H_
