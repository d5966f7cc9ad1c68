#include "report/findings.hpp"

#include <algorithm>
#include <cctype>
#include <regex>

#include "core/error.hpp"
#include "core/text.hpp"

namespace pgbench::report {

std::string fill_findings(const std::string& text, const NamedValues& values, const std::string& source) {
  std::string out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t open = text.find("{{", at), tick = text.find('`', at);
    if (tick < open) {  // a code span is copied as it is: `{{name}}` shows a name
      const std::size_t end = text.find('`', tick + 1);
      const std::size_t stop = end == std::string::npos ? text.size() : end + 1;
      out += text.substr(at, stop - at);
      at = stop;
      continue;
    }
    if (open == std::string::npos) break;
    const std::size_t close = text.find("}}", open + 2);
    if (close == std::string::npos)
      throw ConfigError(source + ": a {{ without its }} (at byte " + std::to_string(open) + ")");
    const std::string name = text.substr(open + 2, close - open - 2);
    const auto it = values.find(name);
    if (it == values.end()) {
      std::vector<std::string> names;
      for (const auto& [k, v] : values) names.push_back(k);
      throw ConfigError(source + ": {{" + name + "}}: the page has no value of this name" +
                        did_you_mean_suffix(name, names) + " (report --values FILE lists them all)");
    }
    out += text.substr(at, open - at) + it->second;
    at = close + 2;
  }
  return at < text.size() ? out + text.substr(at) : out;
}

std::vector<std::string> bare_numbers(const std::string& text, const std::vector<std::string>& allowed) {
  // paragraphs and list items: blocks separated by a blank line or starting with "- "
  std::vector<std::string> blocks{""};
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    const bool blank = line.find_first_not_of(" \t") == std::string::npos;
    if (blank || line.rfind("- ", 0) == 0) blocks.emplace_back();
    if (!blank) blocks.back() += line + "\n";
    start = end + 1;
  }
  static const std::regex placeholder(R"(\{\{[^}]*\}\})"), code("`[^`]*`");
  // a sign (ASCII or U+2212), a decimal point or a percent sign makes a number a result
  static const std::regex number(R"((?:-|\xE2\x88\x92)?\d+(?:[.,]\d+)*(?:\.\d+)?%?)");
  std::vector<std::string> out;
  for (const auto& b : blocks) {
    if (b.find("`pgbench ") != std::string::npos) continue;  // measured by the command it gives
    std::string t = std::regex_replace(std::regex_replace(b, placeholder, " "), code, " ");
    for (auto it = std::sregex_iterator(t.begin(), t.end(), number); it != std::sregex_iterator(); ++it) {
      std::string n = it->str();
      const auto pos = static_cast<std::size_t>(it->position());
      bool signed_ = n[0] == '-' || n[0] == '\xE2';
      if (signed_ && pos > 0 && std::isalnum(static_cast<unsigned char>(t[pos - 1]))) {
        // a hyphen inside a word ("x86-64", "top-10"): no sign
        n = n.substr(n[0] == '-' ? 1 : 3);
        signed_ = false;
      }
      if (pos > 0 && std::isalpha(static_cast<unsigned char>(t[pos - 1])) && !signed_) continue;  // "V1", "x86"
      std::string ascii = n;  // U+2212 as '-', to compare with `allowed`
      if (ascii.rfind("\xE2\x88\x92", 0) == 0) ascii = "-" + ascii.substr(3);
      if (std::find(allowed.begin(), allowed.end(), ascii) != allowed.end()) continue;
      if (signed_ || n.find('.') != std::string::npos || n.back() == '%') out.push_back(n);
    }
  }
  return out;
}

}  // namespace pgbench::report
