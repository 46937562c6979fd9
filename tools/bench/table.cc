#include "tools/bench/table.h"

#include <cmath>
#include <cstdio>

namespace csrbf::bench {

void Table::AddRow(std::vector<std::string> cells) {
  cells.resize(columns.size());
  rows.push_back(std::move(cells));
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

namespace {
std::string CsvLine(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) line += ',';
    line += CsvField(cells[i]);
  }
  // CRLF is what RFC 4180 says; LF is what every tool reads and what diffs
  // well. We write LF.
  return line + "\n";
}

std::string MarkdownCell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out.empty() ? " " : out;
}

std::string MarkdownLine(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const std::string& c : cells) {
    // Appended piecewise: GCC 12 warns (-Wrestrict, a false positive) on
    // const char* + std::string temporaries here.
    line += ' ';
    line += MarkdownCell(c);
    line += " |";
  }
  return line + "\n";
}
}  // namespace

std::string Table::ToCsv() const {
  std::string out = CsvLine(columns);
  for (const auto& r : rows) out += CsvLine(r);
  return out;
}

std::string Table::ToMarkdown() const {
  std::string out = MarkdownLine(columns);
  out += "|";
  for (size_t i = 0; i < columns.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& r : rows) out += MarkdownLine(r);
  return out;
}

std::string FormatNumber(double v, int digits) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace csrbf::bench
