#pragma once
// The method interface: a stateful learner in ask/tell form. Each repeat starts with reset();
// then, update after update, ask() designs the episodes to run and tell() hands back their
// outcomes, which moves the method's state and its current parameters. current() is the
// controller the protocol evaluates. Methods never throw and never print; a method whose state
// became non-finite reports it from tell() and is stopped (the repeat is `diverged`). A method
// that runs outside pgbench (an external program, methods/external.hpp) can fail instead: it
// then reports a fault(), and the run ends that repeat without a result.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "policy/linear_policy.hpp"
#include "rollout/episode_source.hpp"
#include "rollout/rollout.hpp"

namespace pgbench {

// What the run gives a method before reset(): which repeat it serves, the stop flag (SIGINT or
// SIGTERM), and where a line of its own log goes (an external program's stderr). Built-in
// methods ignore it.
struct MethodEnv {
  int repeat = 0;
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const std::string&)> log;  // may be empty
};

// Why a method ended its repeat without a result: an external program that broke the protocol,
// could not be reached, or was stopped by a signal to pgbench.
struct MethodFault {
  enum class Kind { kNone, kBadMessage, kUnavailable, kStopped };
  Kind kind = Kind::kNone;
  std::string message;  // one line: "reply 5 (to ask): /candidates/2: ..."
  explicit operator bool() const { return kind != Kind::kNone; }
  // The exit code of a run that ends with this fault: 65 (broke the protocol) or 69 (unreachable)
  int exit_code() const { return kind == Kind::kBadMessage ? kExitDataErr : kExitUnavailable; }
};

class Method {
 public:
  virtual ~Method() = default;
  virtual void attach(const MethodEnv& env) { (void)env; }
  // Starts a repeat from the parameters theta0 (the policy's ParamLayout); `seed` roots the
  // method's own random streams for this repeat.
  virtual void reset(const Vec& theta0, std::uint64_t seed) = 0;
  // Training episodes of one update (what ask() returns).
  virtual int episodes() const = 0;
  // Whether tell() reads the trajectories (states, actions, rewards) or only each episode's
  // length and return; without, the batch is rolled out without recording it.
  virtual bool needs_trajectories() const = 0;
  // The episodes of the next update; `source` gives their start states and streams.
  virtual std::vector<EpisodeSpec> ask(const EpisodeSource& source) = 0;
  // The outcomes of ask()'s episodes, in order (recorded when needs_trajectories()). Returns
  // false when the method's state or parameters became non-finite.
  virtual bool tell(std::span<const EpisodeSpec> specs, std::span<const Trajectory> batch) = 0;
  // The current parameters: gains, and sigma when the policy learns it.
  virtual const Vec& current() const = 0;
  // Called at each test point of the protocol (after `episode` training episodes), before
  // current() is tested: an external method asks its program for the incumbent here.
  virtual void at_test_point(int episode) { (void)episode; }
  // Announcements of the next ask() and at_test_point(), made for every repeat of a group
  // before any of them is called: an external method sends its requests here, so that the
  // programs of a group work at once. Optional; built-in methods ignore them.
  virtual void prepare_ask() {}
  virtual void prepare_test_point(int episode) { (void)episode; }
  // Called once after the last test of a repeat that ran to its end, with that test's cost.
  virtual void finish(int episodes, double final_cost) {
    (void)episodes;
    (void)final_cost;
  }
  // Set once the method has failed (every call after that is a no-op); kNone for built-in ones.
  virtual const MethodFault& fault() const {
    static const MethodFault none;
    return none;
  }
  // The constant action term u_0 of the current controller u = K x + u_0, for a method whose
  // policy is affine in the raw state (ARS V2 acts on normalised states); empty: none.
  virtual Vec offset() const { return Vec(); }
};

class Estimator;
class Updater;

// The paper's methods: a gradient estimator and an update rule. ask() is the estimator's
// design at the current parameters, tell() its estimate followed by the update (skipped for a
// non-finite gradient, which also ends the repeat), then a learned sigma is kept at or above
// sigma_min. `sigma` is the exploration when it is not learned; an updater that needs the
// Fisher matrix gets it from the same batch (fisher_estimate).
std::unique_ptr<Method> make_gradient_method(std::unique_ptr<Estimator> estimator, std::unique_ptr<Updater> updater,
                                             const ParamLayout& layout, double sigma, double sigma_min);

}  // namespace pgbench
