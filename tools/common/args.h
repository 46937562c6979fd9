// Command-line parsing shared by the tools. Usage errors exit with status 2
// and one line on stderr (as zstd does); runtime errors exit with 1.
#ifndef CSRBF_TOOLS_ARGS_H_
#define CSRBF_TOOLS_ARGS_H_

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace csrbf::tools {

inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

// Walks argv. Options take their value as the next argument or after '='
// ("--points 5000" or "--points=5000").
class Args {
 public:
  Args(int argc, char** argv, const char* tool) : tool_(tool) {
    for (int i = 1; i < argc; ++i) args_.emplace_back(argv[i]);
  }
  bool Done() const { return i_ >= args_.size(); }
  // The current argument; advances.
  std::string Next() {
    std::string a = args_[i_++];
    pending_value_.clear();
    has_pending_ = false;
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      size_t eq = a.find('=');
      if (eq != std::string::npos) {
        pending_value_ = a.substr(eq + 1);
        has_pending_ = true;
        a = a.substr(0, eq);
      }
    }
    current_ = a;
    return a;
  }
  // The value of the option just returned by Next().
  std::string Value() {
    if (has_pending_) {
      has_pending_ = false;
      return pending_value_;
    }
    if (Done()) Usage("option " + current_ + " needs a value");
    return args_[i_++];
  }
  double Number(double lo, double hi) {
    std::string v = Value();
    char* end = nullptr;
    double d = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != 0 || !(d >= lo && d <= hi))
      Usage("option " + current_ + ": '" + v + "' is not a number in [" + Fmt(lo) + ", " + Fmt(hi) + "]");
    return d;
  }
  long Integer(long lo, long hi) {
    std::string v = Value();
    char* end = nullptr;
    long d = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != 0 || d < lo || d > hi)
      Usage("option " + current_ + ": '" + v + "' is not an integer in [" + std::to_string(lo) +
            ", " + std::to_string(hi) + "]");
    return d;
  }
  [[noreturn]] void Usage(const std::string& msg) const {
    std::fprintf(stderr, "%s: %s (see %s --help)\n", tool_, msg.c_str(), tool_);
    std::exit(kExitUsage);
  }
  // An argument no option claimed: an unknown option is a usage error; the
  // first operand goes to *operand; a second one is `second_operand_error`.
  void Operand(const std::string& a, std::string* operand, const char* second_operand_error) const {
    if (a.size() > 1 && a[0] == '-') Usage("unknown option " + a);
    if (!operand->empty()) Usage(second_operand_error);
    *operand = a;
  }
  // For an option given a value with '=' that takes none.
  void NoValue() {
    if (has_pending_) Usage("option " + current_ + " takes no value");
  }

 private:
  static std::string Fmt(double d) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", d);
    return b;
  }
  const char* tool_;
  std::vector<std::string> args_;
  size_t i_ = 0;
  std::string current_, pending_value_;
  bool has_pending_ = false;
};

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_ARGS_H_
