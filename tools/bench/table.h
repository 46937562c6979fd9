// Result tables of csrbf-bench: one Table per figure or measurement, written
// both as CSV (RFC 4180: fields holding a comma, quote, CR or LF are quoted,
// quotes doubled) and as a GitHub Markdown table for BENCHMARKS.md.
//
// Cells are strings, formatted by the caller (FormatNumber below), so the CSV
// and the Markdown show the same digits. Thread-compatible.
#ifndef CSRBF_TOOLS_BENCH_TABLE_H_
#define CSRBF_TOOLS_BENCH_TABLE_H_

#include <string>
#include <vector>

namespace csrbf::bench {

struct Table {
  std::string id;     // file stem of the CSV ("fig1_kernels")
  std::string title;  // heading in BENCHMARKS.md
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // each exactly columns.size() cells

  // Appends a row; a row of the wrong width is padded with "" or truncated,
  // so a caller bug shows as an empty cell rather than a malformed file.
  void AddRow(std::vector<std::string> cells);
  std::string ToCsv() const;
  // Header row, separator, rows; '|' in cells is escaped and newlines become
  // spaces so the table stays one row per line.
  std::string ToMarkdown() const;
};

// One CSV field, quoted when needed.
std::string CsvField(const std::string& s);

// `v` with `digits` digits after the point ("nan"/"inf" spelled as such).
std::string FormatNumber(double v, int digits);

}  // namespace csrbf::bench

#endif  // CSRBF_TOOLS_BENCH_TABLE_H_
