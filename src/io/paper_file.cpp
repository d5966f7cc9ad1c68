#include "io/paper_file.hpp"

#include <cmath>
#include <limits>

#include "config/load.hpp"
#include "core/input.hpp"
#include "io/checked_json.hpp"

namespace pgbench {

Json parse_paper_numbers(const std::string& text, const std::string& source) {
  Json doc = parse_json_text(text, source);
  const JsonIn root(doc, source);
  root.object({"source", "initial_cost", "initial_cost_noisy", "figure2", "tables", "figures"});
  root.at("source").string();
  root.at("initial_cost").number();
  root.at("initial_cost_noisy").number();
  const JsonIn f2 = root.at("figure2");
  f2.object({"initial", "learned", "episodes"});
  f2.at("initial").number();
  f2.at("learned").number();
  f2.at("episodes").int_in(0, std::numeric_limits<int>::max());
  const JsonIn tables = root.at("tables");
  for (std::size_t i = 0, n = tables.array(); i < n; ++i) {
    const JsonIn t = tables[i];
    t.object({"id", "title", "levels", "rows"});
    t.at("id").string();
    t.at("title").string();
    // a level is an integral test cost: the rows' keys are its text ("-120")
    for (std::size_t k = 0, m = t.at("levels").array(); k < m; ++k) {
      const double l = t.at("levels")[k].number();
      if (l != std::round(l) || std::abs(l) > 1e9) t.at("levels")[k].fail("expected a whole number (a test cost)");
    }
    const JsonIn rows = t.at("rows");
    for (std::size_t r = 0, m = rows.array(); r < m; ++r) {
      const JsonIn row = rows[r];
      row.object({"experiment", "label", "paper", "paper_text"});
      row.at("experiment").string();
      row.at("label").string();
      if (const auto pt = row.find("paper_text")) pt->string();
      const JsonIn p = row.at("paper");
      if (!p.json().is_object()) p.fail("expected an object of levels and best, got " + json_kind(p.json()));
      p.at("best").number_or_null();
      for (auto it = p.json().begin(); it != p.json().end(); ++it)
        if (it.key() != "best" && !it.value().is_null()) p.at(it.key()).int_in(0, std::numeric_limits<int>::max());
    }
  }
  const JsonIn figures = root.at("figures");
  for (std::size_t i = 0, n = figures.array(); i < n; ++i) {
    const JsonIn f = figures[i];
    f.object({"id", "title", "experiments", "logx"});
    f.at("id").string();
    f.at("title").string();
    f.at("experiments").strings();
    if (const auto l = f.find("logx")) l->boolean();
  }
  return doc;
}

Json read_paper_numbers(const std::string& path) { return parse_paper_numbers(read_input_file(path), path); }

}  // namespace pgbench
