// Command-line parsing shared by the tools. Usage errors exit with status 2
// and one line on stderr (as zstd does); runtime errors exit with 1.
#ifndef CSRBF_TOOLS_ARGS_H_
#define CSRBF_TOOLS_ARGS_H_

#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace csrbf::tools {

inline constexpr int kExitError = 1;
inline constexpr int kExitUsage = 2;

// Walks argv. Options take their value as the next argument or after '='
// ("--points 5000" or "--points=5000"). An option that takes values may be
// given once: given twice (also as its short alias, e.g. -o and --output) it
// is a usage error naming both, never a silent "the last one wins".
class Args {
 public:
  // `aliases`: pairs of spellings of one option, e.g. {"-o", "--output"}.
  Args(int argc, char** argv, const char* tool,
       std::initializer_list<std::pair<const char*, const char*>> aliases = {})
      : tool_(tool), aliases_(aliases) {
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
    ++occurrence_;
    return a;
  }
  // The value of the option just returned by Next().
  std::string Value() {
    std::string v;
    if (has_pending_) {
      has_pending_ = false;
      v = pending_value_;
    } else {
      if (Done()) Usage("option " + current_ + " needs a value");
      v = args_[i_++];
    }
    // A second value of the same occurrence is fine (an option of two values).
    const std::string key = Canonical(current_);
    for (const Given& g : given_)
      if (g.key == key && g.occurrence != occurrence_)
        Usage(g.spelled + " '" + g.value + "' and " + current_ + " '" + v +
              "': the option takes one value");
    given_.push_back({key, current_, v, occurrence_});
    return v;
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
  std::string Canonical(const std::string& option) const {
    for (const auto& [a, b] : aliases_)
      if (option == a) return b;
    return option;
  }
  struct Given {
    std::string key, spelled, value;
    size_t occurrence;
  };
  const char* tool_;
  std::vector<std::pair<const char*, const char*>> aliases_;
  std::vector<Given> given_;  // the options given a value so far
  size_t occurrence_ = 0;     // counts the arguments Next() returned
  std::vector<std::string> args_;
  size_t i_ = 0;
  std::string current_, pending_value_;
  bool has_pending_ = false;
};

}  // namespace csrbf::tools

#endif  // CSRBF_TOOLS_ARGS_H_
