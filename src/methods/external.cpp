// The external method: one program per repeat, spoken to through runner/child in the requests
// of methods/external_protocol. Every reply is waited for at most external.timeout seconds; the
// first fault ends the conversation (the program's process group is ended and reaped) and is
// kept as fault(), which the learning run reads after each call.
#include "methods/external.hpp"

#include <algorithm>
#include <deque>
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
    int number = 0;
    if (!post("init", external::init_request(info_)) || !await("init", line, number)) return;
    try {
      hello_ = external::parse_hello(line);
    } catch (const ProtocolError& e) {
      bad_reply(number, "init", e.what());
    }
  }

  int episodes() const override { return info_.batch; }
  bool needs_trajectories() const override { return hello_.trajectories; }

  void prepare_ask() override {
    if (!fault_ && !asked_) asked_ = post("ask", external::ask_request(update_, info_.episodes - used_, info_.batch));
  }

  std::vector<EpisodeSpec> ask(const EpisodeSource& source) override {
    prepare_ask();
    asked_ = false;
    std::string line;
    int number = 0;
    if (fault_ || !await("ask", line, number)) return {};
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
      bad_reply(number, "ask", e.what());
      return {};
    }
    return specs;
  }

  // The outcomes are sent, and their acknowledgement read with the next reply: one wait per
  // update instead of two (the program still answers every request, in order)
  bool tell(std::span<const EpisodeSpec> specs, std::span<const Trajectory> batch) override {
    used_ += static_cast<int>(batch.size());
    const int update = update_++;
    if (!fault_) post("tell", external::tell_request(update, specs, batch, hello_.trajectories), true);
    return true;  // a fault, not a divergence, ends the repeat
  }

  const Vec& current() const override { return params_; }

  void prepare_test_point(int episode) override {
    if (!fault_ && !incumbent_asked_) incumbent_asked_ = post("incumbent", external::incumbent_request(episode));
  }

  void at_test_point(int episode) override {
    prepare_test_point(episode);
    incumbent_asked_ = false;
    std::string line;
    int number = 0;
    if (fault_ || !await("incumbent", line, number)) return;
    try {
      params_ = info_.layout.params(external::parse_incumbent(line, info_.layout.gains()), 0.0);
    } catch (const ProtocolError& e) {
      bad_reply(number, "incumbent", e.what());
    }
  }

  void finish(int episodes, double final_cost) override {
    if (fault_ || !child_) return;
    // done first, then the replies still due (a program may hold its last acknowledgement of
    // tell until it has to wait for a request)
    if (!post("done", external::done_request(episodes, final_cost))) return;
    pending_.pop_back();  // done has no reply: the program exits
    std::string line;
    int number = 0;
    if (!await(nullptr, line, number)) return;
    const Child::Status s = child_->finish(c_.timeout);
    if (s == Child::Status::kExited && child_->exit_code() == 0) {
      child_->terminate();
      return;
    }
    if (s == Child::Status::kStopped)
      fail(MethodFault::Kind::kStopped, child_->what());
    else
      fail(MethodFault::Kind::kUnavailable, "after done (request " + std::to_string(requests_) +
                                                "), the program should exit with status 0; " + subject() +
                                                child_->what());
  }

  const MethodFault& fault() const override { return fault_; }

 private:
  struct Pending {
    const char* type;
    int number;
  };

  // Sends a request (held back with `later`, to go with the next one in one write: the program
  // then wakes once for both); its reply is read by await(). False (with the fault set) when
  // the program could not take it.
  bool post(const char* type, const std::string& request, bool later = false) {
    ++requests_;
    pending_.push_back({type, requests_});
    if (!held_.empty()) held_ += '\n';
    held_ += request;
    if (later) return true;
    const Child::Status s = child_->send(held_, c_.timeout);
    held_.clear();
    if (s != Child::Status::kOk) {
      unreachable(requests_, type, s);
      return false;
    }
    return true;
  }
  // Reads the replies in order up to that of the oldest request of `type` (nullptr: all of
  // them), checking the acknowledgements of tell on the way. False with the fault set when one
  // did not come or was not one.
  bool await(const char* type, std::string& reply, int& number) {
    if (!held_.empty() && !post_held()) return false;
    while (!pending_.empty()) {
      const Pending p = pending_.front();
      pending_.pop_front();
      const Child::Status s = child_->receive(reply, c_.timeout);
      if (s != Child::Status::kOk) {
        unreachable(p.number, p.type, s);
        return false;
      }
      number = p.number;
      if (type && std::string(p.type) == type) return true;
      try {
        external::parse_ack(reply);  // only tell's replies come between
      } catch (const ProtocolError& e) {
        bad_reply(p.number, p.type, e.what());
        return false;
      }
    }
    return type == nullptr;
  }
  bool post_held() {
    const Child::Status s = child_->send(held_, c_.timeout);
    held_.clear();
    if (s == Child::Status::kOk) return true;
    unreachable(pending_.back().number, pending_.back().type, s);
    return false;
  }
  // "the program exited with status 3", "the program was killed by signal 9", "no reply within 2 s"
  std::string subject() const {
    const std::string& what = child_->what();
    return what.rfind("killed", 0) == 0 ? "the program was " : what.rfind("no reply", 0) == 0 ? "" : "the program ";
  }
  void unreachable(int number, const char* type, Child::Status s) {
    std::string what = subject() + child_->what();
    const int code = child_->exit_code();
    if (code == 127) what += " (the shell's status for a command not found)";
    if (code == 126) what += " (the shell's status for a command that is not executable)";
    if (code > 128 && code < 128 + 65)
      what += " (the shell's status for a program killed by signal " + std::to_string(code - 128) + ")";
    const std::string at = "request " + std::to_string(number) + " (" + type + "): ";
    if (s == Child::Status::kStopped) return fail(MethodFault::Kind::kStopped, child_->what());
    if (s == Child::Status::kLineTooLong) return fail(MethodFault::Kind::kBadMessage, at + what);
    fail(MethodFault::Kind::kUnavailable, at + what);
  }
  void bad_reply(int number, const char* type, const std::string& what) {
    fail(MethodFault::Kind::kBadMessage, "reply " + std::to_string(number) + " (to " + type + "): " + what);
  }
  void fail(MethodFault::Kind kind, const std::string& message) {
    fault_.kind = kind;
    fault_.message = message;
    pending_.clear();
    held_.clear();
    if (child_) child_->terminate();
  }

  ExternalConfig c_;
  external::InitInfo info_;
  MethodEnv env_;
  std::unique_ptr<Child> child_;
  external::Hello hello_;
  MethodFault fault_;
  Vec params_;
  std::deque<Pending> pending_;  // requests sent whose replies are still to be read, oldest first
  std::string held_;             // requests not yet written (lines without the last newline)
  bool asked_ = false, incumbent_asked_ = false;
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
