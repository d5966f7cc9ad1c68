// The external method: one program per repeat, spoken to through runner/child in the requests
// of methods/external_protocol. Every reply is waited for at most external.timeout seconds; the
// first fault ends the conversation (the program's process group is ended and reaped) and is
// kept as fault(), which the learning run reads after each call.
#include "methods/external.hpp"

#include <algorithm>
#include <optional>
#include <utility>

#include "core/error.hpp"
#include "methods/direct_search.hpp"
#include "methods/external_protocol.hpp"
#include "runner/child.hpp"

namespace pgbench {

namespace {

using external::ProtocolError;

class ExternalMethod final : public Method {
 public:
  ExternalMethod(const ExternalConfig& c, external::InitInfo info) : c_(c), info_(std::move(info)) {}

  void attach(const MethodEnv& env) override { env_ = env; }

  void reset(const Vec& theta0, std::uint64_t seed) override {
    params_ = theta0;
    info_.initial = info_.layout.gains_of(theta0);
    info_.seed = seed;
    info_.repeat = env_.repeat;
    used_ = 0;
    update_ = 0;
    child_ = std::make_unique<Child>(c_.command, "", env_.log, env_.stop);
    std::string line;
    if (!exchange("init", external::init_request(info_), line)) return;
    try {
      hello_ = external::parse_hello(line);
    } catch (const ProtocolError& e) {
      bad_reply("init", e.what());
    }
  }

  int episodes() const override { return info_.batch; }
  bool needs_trajectories() const override { return hello_.trajectories; }

  std::vector<EpisodeSpec> ask(const EpisodeSource& source) override {
    std::string line;
    if (fault_ || !exchange("ask", external::ask_request(update_, info_.episodes - used_, info_.batch), line))
      return {};
    std::vector<EpisodeSpec> specs;
    try {
      const auto candidates = external::parse_candidates(line, info_.batch, info_.layout.gains());
      for (std::size_t k = 0; k < candidates.size(); ++k) {
        EpisodeSpec e = probe_spec(candidates[k].gains, source, candidates[k].slot);
        e.sigma = candidates[k].sigma;
        e.policy_seed = source.policy_seed(k);  // its own exploration, also where slots are shared
        specs.push_back(std::move(e));
      }
    } catch (const ProtocolError& e) {
      bad_reply("ask", e.what());
      return {};
    }
    return specs;
  }

  bool tell(std::span<const EpisodeSpec> specs, std::span<const Trajectory> batch) override {
    used_ += static_cast<int>(batch.size());
    std::string line;
    const int update = update_++;
    if (fault_ || !exchange("tell", external::tell_request(update, specs, batch, hello_.trajectories), line))
      return true;  // the fault, not a divergence, ends the repeat
    try {
      external::parse_ack(line);
    } catch (const ProtocolError& e) {
      bad_reply("tell", e.what());
    }
    return true;
  }

  const Vec& current() const override { return params_; }

  void at_test_point(int episode) override {
    std::string line;
    if (fault_ || !exchange("incumbent", external::incumbent_request(episode), line)) return;
    try {
      params_ = info_.layout.params(external::parse_incumbent(line, info_.layout.gains()), 0.0);
    } catch (const ProtocolError& e) {
      bad_reply("incumbent", e.what());
    }
  }

  void finish(int episodes, double final_cost) override {
    if (fault_ || !child_) return;
    ++requests_;
    if (!sent("done", external::done_request(episodes, final_cost))) return;
    const Child::Status s = child_->finish(c_.timeout);
    if (s == Child::Status::kExited && child_->exit_code() == 0) {
      child_->terminate();
      return;
    }
    if (s == Child::Status::kStopped)
      fail(MethodFault::Kind::kStopped, child_->what());
    else
      fail(MethodFault::Kind::kUnavailable, "after done (request " + std::to_string(requests_) +
                                                "), the program should exit with status 0; it " + child_->what());
  }

  const MethodFault& fault() const override { return fault_; }

 private:
  // Sends a request and reads its reply; false (with the fault set) when the program could not
  // take it or did not answer
  bool exchange(const char* type, const std::string& request, std::string& reply) {
    ++requests_;
    if (!sent(type, request)) return false;
    const Child::Status s = child_->receive(reply, c_.timeout);
    if (s == Child::Status::kOk) return true;
    unreachable(type, s);
    return false;
  }
  bool sent(const char* type, const std::string& request) {
    const Child::Status s = child_->send(request, c_.timeout);
    if (s == Child::Status::kOk) return true;
    unreachable(type, s);
    return false;
  }
  void unreachable(const char* type, Child::Status s) {
    std::string what = child_->what();
    if (child_->exit_code() == 127) what += " (the shell's status for a command not found)";
    if (child_->exit_code() == 126) what += " (the shell's status for a command that is not executable)";
    if (child_->exit_code() > 128 && child_->exit_code() < 128 + 65)
      what += " (the shell's status for a program killed by signal " + std::to_string(child_->exit_code() - 128) + ")";
    // "the program exited with status 3", "the program was killed by signal 9", "no reply within 2 s"
    const auto starts = [&](const char* w) { return what.rfind(w, 0) == 0; };
    const std::string subject = starts("killed") ? "the program was " : starts("no reply") ? "" : "the program ";
    const std::string at = "request " + std::to_string(requests_) + " (" + type + "): " + subject;
    if (s == Child::Status::kStopped) return fail(MethodFault::Kind::kStopped, what);
    if (s == Child::Status::kLineTooLong) return fail(MethodFault::Kind::kBadMessage, at + what);
    fail(MethodFault::Kind::kUnavailable, at + what);
  }
  void bad_reply(const char* type, const std::string& what) {
    fail(MethodFault::Kind::kBadMessage, "reply " + std::to_string(requests_) + " (to " + type + "): " + what);
  }
  void fail(MethodFault::Kind kind, const std::string& message) {
    fault_.kind = kind;
    fault_.message = message;
    if (child_) child_->terminate();
  }

  ExternalConfig c_;
  external::InitInfo info_;
  MethodEnv env_;
  std::unique_ptr<Child> child_;
  external::Hello hello_;
  MethodFault fault_;
  Vec params_;
  int used_ = 0, update_ = 0, requests_ = 0;
};

}  // namespace

std::unique_ptr<Method> make_external_method(const CoreConfig& core, const ExternalConfig& c, const Plant& plant,
                                             const ParamLayout& layout) {
  external::InitInfo info;
  info.plant = core.plant.name;
  info.spec = plant.spec();
  info.layout = layout;
  info.episodes = core.protocol.episodes;
  info.batch = core.protocol.episodes_per_update;
  info.eval_every = core.protocol.eval_every;
  info.train_steps = core.protocol.train_steps;
  info.args = c.args;
  return std::make_unique<ExternalMethod>(c, std::move(info));
}

void validate_external(const ExternalConfig& c) {
  if (c.command.find_first_not_of(" \t") == std::string::npos)
    throw ConfigError(
        "/estimator/external/command: the external method needs the program to run (--command or "
        "estimator.external.command), e.g. 'python3 examples/methods/random_search.py'");
}

}  // namespace pgbench
