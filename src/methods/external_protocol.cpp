// The external method's messages (docs/external-methods.md). Requests are single-line JSON
// objects with "type" first; numbers are written in their shortest exact form, so a client
// reads back the very doubles pgbench holds. Replies are read strictly: an unknown key, a
// missing one, a wrong type or size, or a number that is not finite is refused by its pointer.
#include "methods/external_protocol.hpp"

#include <algorithm>
#include <cmath>

#include "core/json.hpp"

namespace pgbench::external {

ProtocolError::ProtocolError(const std::string& pointer, const std::string& what)
    : std::runtime_error(pointer.empty() ? what : pointer + ": " + what), pointer_(pointer) {}

namespace {

Json vec_json(const double* x, std::size_t n) {
  Json a = Json::array();
  for (std::size_t i = 0; i < n; ++i) a.push_back(finite_or_null(x[i]));
  return a;
}
Json vec_json(const Vec& v) { return vec_json(v.data(), static_cast<std::size_t>(v.size())); }

std::string line_of(const Json& j) { return j.dump(); }

// The reply as a JSON object; "not JSON" names where it stopped, and what Python writes for a
// non-finite float
Json parse_reply(const std::string& line) {
  Json j;
  try {
    j = Json::parse(line);
  } catch (const Json::exception& e) {
    std::string what = e.what();
    if (const auto at = what.find("syntax error"); at != std::string::npos) what = what.substr(at);
    std::string hint;
    for (const char* word : {"NaN", "Infinity"})
      if (line.find(word) != std::string::npos)
        hint =
            " (NaN and Infinity are not JSON: a number must be finite; Python's json.dumps writes them unless "
            "allow_nan=False)";
    throw ProtocolError("", "not JSON: " + what + hint);
  }
  if (!j.is_object()) throw ProtocolError("", std::string("expected a JSON object, got ") + j.type_name());
  return j;
}

// every key of `j` must be one of `allowed`
void only_keys(const Json& j, const std::string& at, std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* k) { return it.key() == k; });
    if (!known) {
      std::string list;
      for (const char* k : allowed) list += std::string(list.empty() ? "" : ", ") + k;
      throw ProtocolError(at + "/" + it.key(), "unknown key (this reply takes " + (list.empty() ? "none" : list) + ")");
    }
  }
}

const Json& required(const Json& j, const std::string& at, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) throw ProtocolError(at + "/" + key, "missing");
  return *it;
}

double finite_number(const Json& j, const std::string& at) {
  if (!j.is_number()) throw ProtocolError(at, std::string("expected a number, got ") + compact_json(j));
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw ProtocolError(at, "expected a finite number");
  return x;
}

Vec gains_of(const Json& j, const std::string& at, std::size_t gains) {
  if (!j.is_array()) throw ProtocolError(at, std::string("expected an array of numbers, got ") + j.type_name());
  if (j.size() != gains)
    throw ProtocolError(
        at, "expected " + std::to_string(gains) + " numbers (the policy's gains), got " + std::to_string(j.size()));
  Vec v(static_cast<Eigen::Index>(gains));
  for (std::size_t i = 0; i < gains; ++i)
    v[static_cast<Eigen::Index>(i)] = finite_number(j[i], at + "/" + std::to_string(i));
  return v;
}

std::string text_of(const Json& j, const std::string& at) {
  if (!j.is_string()) throw ProtocolError(at, std::string("expected a string, got ") + j.type_name());
  return j.get<std::string>();
}

Json names_json(const std::vector<std::string>& names, const std::vector<std::string>& units) {
  Json a = Json::array();
  for (std::size_t i = 0; i < names.size(); ++i)
    a.push_back({{"name", names[i]}, {"unit", i < units.size() ? units[i] : std::string()}});
  return a;
}

}  // namespace

std::string init_request(const InitInfo& info) {
  Json j;
  j["type"] = "init";
  j["protocol"] = kProtocolVersion;
  j["repeat"] = info.repeat;
  j["seed"] = info.seed;
  j["plant"] = {{"name", info.plant},
                {"state", names_json(info.spec.state_names, info.spec.state_units)},
                {"action", names_json(info.spec.action_names, info.spec.action_units)}};
  j["policy"] = {{"gains", info.layout.gains()},
                 {"state_dim", info.layout.state_dim},
                 {"action_dim", info.layout.action_dim},
                 {"layout", "u = K x, K row-major: gain a*state_dim + j multiplies state j in action a"}};
  j["initial"] = vec_json(info.initial);
  j["budget"] = {{"episodes", info.episodes},
                 {"batch", info.batch},
                 {"eval_every", info.eval_every},
                 {"train_steps", info.train_steps}};
  j["args"] = info.args.empty() ? Json::object() : Json::parse(info.args);
  return line_of(j);
}

Hello parse_hello(const std::string& line) {
  const Json j = parse_reply(line);
  only_keys(j, "", {"name", "version", "trajectories"});
  Hello h;
  h.name = text_of(required(j, "", "name"), "/name");
  if (h.name.empty()) throw ProtocolError("/name", "expected a non-empty string");
  if (const auto v = j.find("version"); v != j.end()) h.version = text_of(*v, "/version");
  const Json& t = required(j, "", "trajectories");
  if (!t.is_boolean())
    throw ProtocolError("/trajectories", std::string("expected true or false, got ") + compact_json(t));
  h.trajectories = t.get<bool>();
  return h;
}

std::string ask_request(int update, int episodes_left, int batch) {
  Json j;
  j["type"] = "ask";
  j["update"] = update;
  j["episodes_left"] = episodes_left;
  j["batch"] = batch;
  return line_of(j);
}

std::vector<Candidate> parse_candidates(const std::string& line, int batch, std::size_t gains) {
  const Json j = parse_reply(line);
  only_keys(j, "", {"candidates"});
  const Json& c = required(j, "", "candidates");
  if (!c.is_array()) throw ProtocolError("/candidates", std::string("expected an array, got ") + c.type_name());
  if (c.size() != static_cast<std::size_t>(batch))
    throw ProtocolError("/candidates", "expected " + std::to_string(batch) + " candidates (the ask's batch), got " +
                                           std::to_string(c.size()));
  std::vector<Candidate> out(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::string at = "/candidates/" + std::to_string(k);
    Candidate& x = out[k];
    x.slot = k;
    if (c[k].is_array()) {
      x.gains = gains_of(c[k], at, gains);
      continue;
    }
    if (!c[k].is_object())
      throw ProtocolError(at, std::string("expected an array of gains or an object, got ") + c[k].type_name());
    only_keys(c[k], at, {"params", "sigma", "slot"});
    x.gains = gains_of(required(c[k], at, "params"), at + "/params", gains);
    if (const auto s = c[k].find("sigma"); s != c[k].end()) {
      x.sigma = finite_number(*s, at + "/sigma");
      if (x.sigma < 0.0) throw ProtocolError(at + "/sigma", "expected a standard deviation >= 0");
    }
    if (const auto s = c[k].find("slot"); s != c[k].end()) {
      if (!s->is_number_integer() || s->get<std::int64_t>() < 0 || s->get<std::int64_t>() >= batch)
        throw ProtocolError(at + "/slot",
                            "expected an integer in [0, " + std::to_string(batch) + "), got " + compact_json(*s));
      x.slot = static_cast<std::size_t>(s->get<std::int64_t>());
    }
  }
  return out;
}

std::string tell_request(int update, std::span<const EpisodeSpec> specs, std::span<const Trajectory> batch,
                         bool trajectories) {
  Json j;
  j["type"] = "tell";
  j["update"] = update;
  Json eps = Json::array();
  for (std::size_t k = 0; k < batch.size(); ++k) {
    const Trajectory& tr = batch[k];
    Json e;
    e["return"] = finite_or_null(tr.ret);
    e["length"] = tr.length;
    e["failed"] = tr.failed;
    if (trajectories) {
      const auto len = static_cast<std::size_t>(tr.length);
      Json states = Json::array(), actions = Json::array(), noise = Json::array();
      for (std::size_t t = 0; t <= len; ++t) states.push_back(vec_json(tr.state(t), tr.state_dim));
      const Vec& gains = specs[k].gains;
      for (std::size_t t = 0; t < len; ++t) {
        actions.push_back(vec_json(tr.action(t), tr.action_dim));
        std::vector<double> eps_t(tr.action_dim);
        for (std::size_t a = 0; a < tr.action_dim; ++a)
          eps_t[a] = tr.action(t)[a] - policy_mean(gains.data() + a * tr.state_dim, tr.state(t), tr.state_dim);
        noise.push_back(vec_json(eps_t.data(), eps_t.size()));
      }
      e["states"] = std::move(states);
      e["actions"] = std::move(actions);
      e["rewards"] = vec_json(tr.rewards.data(), std::min(len, tr.rewards.size()));
      e["noise"] = std::move(noise);
    }
    eps.push_back(std::move(e));
  }
  j["episodes"] = std::move(eps);
  return line_of(j);
}

void parse_ack(const std::string& line) {
  const Json j = parse_reply(line);
  only_keys(j, "", {});
}

std::string incumbent_request(int episode) {
  Json j;
  j["type"] = "incumbent";
  j["episode"] = episode;
  return line_of(j);
}

Vec parse_incumbent(const std::string& line, std::size_t gains) {
  const Json j = parse_reply(line);
  only_keys(j, "", {"params"});
  return gains_of(required(j, "", "params"), "/params", gains);
}

std::string done_request(int episodes, double final_cost) {
  Json j;
  j["type"] = "done";
  j["episodes"] = episodes;
  j["final_cost"] = finite_or_null(final_cost);
  return line_of(j);
}

}  // namespace pgbench::external
