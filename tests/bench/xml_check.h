// A minimal well-formedness checker for the SVG the bench writes: balanced
// tags, quoted attributes, no raw '<' or stray '&' in text. Not a general XML
// parser (no DTD, CDATA or processing instructions beyond the prolog).
#ifndef CSRBF_TESTS_BENCH_XML_CHECK_H_
#define CSRBF_TESTS_BENCH_XML_CHECK_H_

#include <map>
#include <string>
#include <vector>

namespace csrbf::bench::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
};

// Returns "" when well-formed (and fills *elements in document order), else
// a description of the first problem.
inline std::string CheckXml(const std::string& s, std::vector<XmlElement>* elements) {
  std::vector<std::string> stack;
  size_t i = 0;
  if (s.rfind("<?xml", 0) == 0) {
    i = s.find("?>");
    if (i == std::string::npos) return "unterminated prolog";
    i += 2;
  }
  auto entity_ok = [&](size_t at) {
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
      if (s.compare(at, std::string(e).size(), e) == 0) return true;
    return false;
  };
  bool root_seen = false;
  while (i < s.size()) {
    if (s[i] != '<') {
      if (s[i] == '&' && !entity_ok(i)) return "bad entity at " + std::to_string(i);
      if (s[i] == '>') return "raw '>' in text at " + std::to_string(i);
      if (stack.empty() && !std::isspace((unsigned char)s[i])) return "text outside the root";
      ++i;
      continue;
    }
    if (s.compare(i, 2, "</") == 0) {
      const size_t end = s.find('>', i);
      if (end == std::string::npos) return "unterminated end tag";
      const std::string name = s.substr(i + 2, end - i - 2);
      if (stack.empty() || stack.back() != name) return "mismatched </" + name + ">";
      stack.pop_back();
      i = end + 1;
      continue;
    }
    // Start tag.
    size_t j = i + 1;
    while (j < s.size() && (std::isalnum((unsigned char)s[j]) || s[j] == '-' || s[j] == ':')) ++j;
    XmlElement e;
    e.name = s.substr(i + 1, j - i - 1);
    if (e.name.empty()) return "empty tag name at " + std::to_string(i);
    if (stack.empty() && root_seen) return "second root element";
    root_seen = true;
    bool self_closing = false;
    for (;;) {
      while (j < s.size() && std::isspace((unsigned char)s[j])) ++j;
      if (j >= s.size()) return "unterminated tag " + e.name;
      if (s[j] == '>') { ++j; break; }
      if (s.compare(j, 2, "/>") == 0) { j += 2; self_closing = true; break; }
      size_t k = j;
      while (k < s.size() && s[k] != '=' && !std::isspace((unsigned char)s[k])) ++k;
      const std::string attr = s.substr(j, k - j);
      if (k >= s.size() || s[k] != '=' || k + 1 >= s.size() || s[k + 1] != '"')
        return "unquoted attribute " + attr + " in " + e.name;
      const size_t close = s.find('"', k + 2);
      if (close == std::string::npos) return "unterminated attribute " + attr;
      const std::string value = s.substr(k + 2, close - k - 2);
      if (value.find('<') != std::string::npos) return "'<' in attribute " + attr;
      if (e.attributes.count(attr)) return "duplicate attribute " + attr;
      e.attributes[attr] = value;
      j = close + 1;
    }
    if (!self_closing) stack.push_back(e.name);
    elements->push_back(std::move(e));
    i = j;
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (!root_seen) return "no root element";
  return "";
}

}  // namespace csrbf::bench::test

#endif  // CSRBF_TESTS_BENCH_XML_CHECK_H_
