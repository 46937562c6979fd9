// A minimal JSON object writer for the tools' --json output: one flat or
// nested object, keys in insertion order, numbers printed so that they parse
// back to the same double.
#ifndef CSRBF_TOOLS_JSON_WRITER_H_
#define CSRBF_TOOLS_JSON_WRITER_H_

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace csrbf::tools {

class JsonWriter {
 public:
  // Constructed, not assigned: GCC 12 warns falsely (-Wrestrict) on the
  // assignment once a caller passes the writer to another function.
  JsonWriter() : out_("{") {}
  void Key(std::string_view k) {
    Comma();
    Quote(k);
    out_ += ":";
  }
  void Value(double v) {
    if (!std::isfinite(v)) {
      out_ += "null";  // JSON has no NaN/Inf
      return;
    }
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    out_ += b;
  }
  void Value(uint64_t v) { out_ += std::to_string(v); }
  void Value(int v) { out_ += std::to_string(v); }
  void Value(unsigned v) { out_ += std::to_string(v); }
  void Value(bool v) { out_ += v ? "true" : "false"; }
  void Value(std::string_view s) { Quote(s); }
  void Value(const char* s) { Quote(s); }
  void Array(std::string_view k, double a, double b, double c) {
    Key(k);
    out_ += "[";
    Value(a);
    out_ += ",";
    Value(b);
    out_ += ",";
    Value(c);
    out_ += "]";
  }
  template <typename T>
  void Field(std::string_view k, T v) {
    Key(k);
    Value(v);
  }
  void BeginObject(std::string_view k) {
    Key(k);
    out_ += "{";
    first_ = true;
  }
  void EndObject() {
    out_ += "}";
    first_ = false;
  }
  std::string Finish() { return out_ + "}\n"; }

 private:
  void Comma() {
    if (!first_) out_ += ",";
    first_ = false;
  }
  void Quote(std::string_view s) {
    out_ += '"';
    for (char c : s) {
      if (c == '"' || c == '\\') {
        out_ += '\\';
        out_ += c;
      } else if (uint8_t(c) < 0x20) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", c);
        out_ += b;
      } else {
        out_ += c;
      }
    }
    out_ += '"';
  }
  std::string out_;
  bool first_ = true;
};

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_JSON_WRITER_H_
