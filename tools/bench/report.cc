#include "tools/bench/report.h"

#include <cstdio>

namespace csrbf::bench {

Status WriteTextFile(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status(ErrorCode::kIoError, "cannot write " + path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) return Status(ErrorCode::kIoError, "cannot write " + path);
  return Status::Ok();
}

void Report::BeginSection(const std::string& id, const std::string& title) {
  (void)FlushSection();
  section_id_ = id;
  section_ = "## " + title + "\n\n";
}

void Report::Text(const std::string& markdown) { section_ += markdown + "\n\n"; }

Status Report::AddTable(const Table& t) {
  CSRBF_RETURN_IF_ERROR(WriteTextFile(Path(t.id + ".csv"), t.ToCsv()));
  if (!t.title.empty()) section_ += "**" + t.title + "** ([" + t.id + ".csv](" + t.id + ".csv))\n\n";
  section_ += t.ToMarkdown() + "\n";
  return Status::Ok();
}

Status Report::AddPlot(const std::string& id, SvgPlot& plot) {
  CSRBF_RETURN_IF_ERROR(WriteTextFile(Path(id + ".svg"), plot.Render()));
  AddImage(id + ".svg", id);
  return Status::Ok();
}

void Report::AddImage(const std::string& file, const std::string& alt) {
  section_ += "![" + alt + "](" + file + ")\n\n";
}

Status Report::FlushSection() {
  if (section_id_.empty()) return Status::Ok();
  Status s = WriteTextFile(Path(section_id_ + ".md"), section_);
  all_ += section_;
  section_id_.clear();
  section_.clear();
  return s;
}

Status Report::Finish(const std::string& preamble) {
  CSRBF_RETURN_IF_ERROR(FlushSection());
  return WriteTextFile(Path("BENCHMARKS.md"), preamble + all_);
}

}  // namespace csrbf::bench
