#pragma once
// The hand-written findings of a generated page, with every number computed: a findings file
// (`report --notes`) quotes the page's values by name, {{vpg-rprop.noise-free.iqm_final}}, and
// the report fills each from the same numbers its tables print (report/beyond.cpp lists the
// names; `report --values FILE` writes them all). A name the page has not is refused, so a
// finding cannot quote a number that no table shows. Ranking words come from the values too:
// {{best.noisy.iqm_final}} is the method with the highest IQM final cost on the noisy plant.
#include <map>
#include <string>
#include <vector>

namespace pgbench::report {

using NamedValues = std::map<std::string, std::string>;

// `text` with every {{name}} replaced by its value (code spans, `...`, are left as they are).
// ConfigError naming `source`, the name and the nearest known names when one is unknown.
std::string fill_findings(const std::string& text, const NamedValues& values, const std::string& source);

// The numbers a findings file states by hand: those with a decimal point, a sign or a percent
// sign, outside {{...}} and `code`, in paragraphs and list items that give no `pgbench` command
// to measure them, other than the `allowed` ones (the page's levels, "-120", with '-' for a
// minus sign). The docs tests require none.
std::vector<std::string> bare_numbers(const std::string& text, const std::vector<std::string>& allowed = {});

}  // namespace pgbench::report
