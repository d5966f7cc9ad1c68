#include "cli/usage_error.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <vector>

#include "core/text.hpp"

namespace pgbench::cli {
namespace {

std::string prefix(const std::string& command) { return command.empty() ? "pgbench: " : "pgbench " + command + ": "; }

std::string help_hint(const std::string& command) {
  return command.empty() ? "'pgbench help' lists the commands" : "'pgbench help " + command + "' lists its options";
}

const CLI::App* subcommand(const CLI::App& app, const std::string& command) {
  if (command.empty()) return nullptr;
  for (const CLI::App* s : app.get_subcommands({})) {
    if (s->get_name() == command) return s;
  }
  return nullptr;
}

// The option named `name` ("--seeds", or a positional's name) of the command, or of the app.
const CLI::Option* find_option(const CLI::App& app, const CLI::App* sub, const std::string& name) {
  for (const CLI::App* a : {sub, &app}) {
    if (a == nullptr) continue;
    if (const CLI::Option* o = a->get_option_no_throw(name)) return o;
  }
  return nullptr;
}

bool positional(const CLI::Option* o) { return o != nullptr && o->get_lnames().empty() && o->get_snames().empty(); }

// How an option is named in a message: its long flag, or a positional's name in capitals.
std::string shown_name(const CLI::Option* o, const std::string& fallback) {
  if (!positional(o)) return fallback;
  std::string n = o->get_name();
  for (char& c : n) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return n;
}

// The kind of value an option takes, from its type name ("INT", "UINT", "FLOAT", "TEXT", and
// CLI11's decorations such as "INT:INT in [0 - 1024]").
std::string expected_kind(const CLI::Option* o) {
  const std::string t = o == nullptr ? "" : o->get_type_name();
  if (t.rfind("UINT", 0) == 0) return "a whole number >= 0";
  if (t.rfind("INT", 0) == 0) return "an integer";
  if (t.rfind("FLOAT", 0) == 0) return "a number";
  return "a value";
}

// A number as a person writes it: 0 for "0.000000", and no bound at all for the largest double.
std::string number_text(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || errno == ERANGE) return text;
  if (std::fabs(x) > 1e300) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return buf;
}

// "Value 5000 not in range 0 to 1024" -> "5000 is out of range (must be in [0, 1024])"
std::string validation_text(const std::string& rest) {
  static const std::regex range(R"(^Value (\S+) not in range (\S+) to (\S+)$)");
  static const std::regex member(R"(^(.*) not in \{(.*)\}$)");
  std::smatch m;
  if (std::regex_match(rest, m, range)) {
    const std::string lo = number_text(m[2]), hi = number_text(m[3]);
    std::string bound = hi.empty() ? "must be >= " + lo : "must be in [" + lo + ", " + hi + "]";
    return "\"" + m[1].str() + "\" is out of range (" + bound + ")";
  }
  if (std::regex_match(rest, m, member)) {
    std::string choices = m[2];
    for (std::size_t p = 0; (p = choices.find(',', p)) != std::string::npos; p += 2) choices.replace(p, 1, ", ");
    return "\"" + m[1].str() + "\" is not one of " + choices;
  }
  return rest;
}

}  // namespace

std::string usage_error_line(const CLI::ParseError& e, const CLI::App& app, const std::string& command) {
  const CLI::App* sub = subcommand(app, command);
  const std::string what = e.what();
  const std::string head = prefix(command);
  std::smatch m;
  // CLI11's texts, as CLI11 2.x words them
  static const std::regex conversion(R"(^Could not convert: (\S+) = (.*)$)");
  static const std::regex named(R"(^(\S+): (.*)$)");
  static const std::regex missing_value(R"(^\d+ required (\S+) missing$)");
  static const std::regex at_most(R"(^At Most (\d+) required but received (\d+)$)");
  static const std::regex required(R"(^(\S+) is required$)");
  static const std::regex excludes(R"(^(\S+) excludes (\S+)$)");
  if (std::regex_match(what, m, conversion)) {
    const CLI::Option* o = find_option(app, sub, m[1]);
    const std::string text = m[2];
    const std::string kind = expected_kind(o);
    const bool whole =
        !text.empty() && text.find_first_not_of("0123456789", text[0] == '-' ? 1 : 0) == std::string::npos;
    if (whole && kind == "an integer")
      return head + shown_name(o, m[1]) + ": " + text +
             (text[0] == '-' ? " is too small (at least -2147483648)" : " is too large (at most 2147483647)");
    return head + shown_name(o, m[1]) + ": \"" + text + "\" is not " + kind;
  }
  if (std::regex_match(what, m, excludes)) return head + m[1].str() + " and " + m[2].str() + " exclude each other";
  if (what == "A subcommand is required") return "pgbench: a command is required; " + help_hint("");
  if (std::regex_match(what, m, required)) {
    const CLI::Option* o = find_option(app, sub, m[1]);
    return head + shown_name(o, m[1]) + " is required; " + help_hint(command);
  }
  if (std::regex_match(what, m, named)) {
    const std::string name = m[1], rest = m[2];
    const CLI::Option* o = find_option(app, sub, name);
    const std::string shown = shown_name(o, name);
    std::smatch r;
    if (std::regex_match(rest, r, missing_value)) return head + shown + " needs " + expected_kind(o);
    if (std::regex_match(rest, r, at_most))
      return head + shown + " is given " + r[2].str() + " times; give it " +
             (r[1].str() == "1" ? "once" : "at most " + r[1].str() + " times");
    return head + shown + ": " + validation_text(rest);
  }
  return head + what;
}

std::string extras_line(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  if (subs.empty()) return "";
  const CLI::App* sub = subs.front();
  std::vector<std::string> flags;
  for (const CLI::App* a : {sub, &app})
    for (const CLI::Option* o : a->get_options())
      for (const auto& n : o->get_lnames()) flags.push_back("--" + n);
  const std::string name = sub->get_name();
  const std::vector<std::string> rest = app.remaining(true);
  for (const auto& a : rest) {
    if (a.rfind("--", 0) != 0) continue;
    const std::string flag = a.substr(0, a.find('='));
    const std::string hint = did_you_mean(flag, flags);
    return prefix(name) + "unknown option " + flag + (hint.empty() ? "" : " (did you mean " + hint + "?)") + "; " +
           help_hint(name);
  }
  if (!rest.empty()) return prefix(name) + "unexpected argument \"" + rest.front() + "\"; " + help_hint(name);
  return "";
}

std::string usage_error_line(const std::string& what, const std::string& command) {
  std::string text = what;
  if (!command.empty() && text.rfind(command + ": ", 0) == 0) text = text.substr(command.size() + 2);
  return prefix(command) + text;
}

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(text.c_str(), &end);
        // not a number, or not a finite one: the conversion or the finite check says so
        if (end == text.c_str() || *end != '\0' || !std::isfinite(x)) return "";
        return x > 0.0 ? "" : "\"" + text + "\" is not > 0";
      },
      "", "positive");
}

CLI::Option* in_range(CLI::Option* o, long long lo, long long hi) {
  o->check(CLI::Range(lo, hi).description(""));
  o->description(o->get_description() + " (" + std::to_string(lo) + " .. " + std::to_string(hi) + ")");
  return o;
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) return "";
        return "\"" + text + "\" is not a whole number >= 0";
      },
      "", "unsigned");
}

}  // namespace pgbench::cli
