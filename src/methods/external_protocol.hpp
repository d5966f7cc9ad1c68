#pragma once
// The JSON-lines protocol between pgbench and an external method (docs/external-methods.md):
// the requests pgbench writes, and the checked reading of the client's replies. Pure functions
// of their inputs, without a process: methods/external.cpp holds the conversation, and
// tests/test_external.cpp checks each message against its documented form. A reply that is not
// what the protocol says throws ProtocolError naming the field by its JSON pointer; nothing
// else here throws.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"
#include "rollout/rollout.hpp"

namespace pgbench::external {

// The protocol's version, the init request's "protocol"; a client that does not know it
// should exit with a message on stderr.
inline constexpr int kProtocolVersion = 1;

// A reply that breaks the protocol: `pointer` is the JSON pointer of the bad field ("" for the
// line as a whole), what() the whole message ("/candidates/3/params/1: expected a finite number,
// got null").
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(const std::string& pointer, const std::string& what);
  const std::string& pointer() const { return pointer_; }

 private:
  std::string pointer_;
};

// What the init request tells the client about its repeat.
struct InitInfo {
  std::string plant;  // plant.name
  PlantSpec spec;
  ParamLayout layout;
  Vec initial;  // the initial gains, row-major (action_dim x state_dim)
  std::uint64_t seed = 0;
  int repeat = 0;
  int episodes = 0;     // the training budget, protocol.episodes
  int batch = 0;        // candidates of each ask, protocol.episodes_per_update
  int eval_every = 0;   // a test of the incumbent every this many episodes (and at the end)
  int train_steps = 0;  // steps of a training episode
  std::string args;     // estimator.external.args, a JSON object's text
};
std::string init_request(const InitInfo& info);

// The init reply: {"name": "...", "version": "...", "trajectories": true|false}
// ("version" optional).
struct Hello {
  std::string name, version;
  bool trajectories = false;
};
Hello parse_hello(const std::string& line);

std::string ask_request(int update, int episodes_left, int batch);

// One candidate of an ask reply: gains (as many as the policy has), an exploration sigma of
// Gaussian action noise (0: the deterministic policy), and the slot whose start state and plant
// noise it runs with (common random numbers: two candidates may share one).
struct Candidate {
  Vec gains;
  double sigma = 0.0;
  std::size_t slot = 0;
};
// {"candidates": [c_0, ..., c_{batch-1}]}, each c_k either an array of `gains` numbers or
// {"params": [...], "sigma": s, "slot": j} (sigma and slot optional: 0 and k).
std::vector<Candidate> parse_candidates(const std::string& line, int batch, std::size_t gains);

// The outcomes of an ask's episodes: each episode's return (null when not finite), length and
// whether it failed; with trajectories, its states (length + 1), actions (the sampled, unclipped
// u_t), rewards and the exploration noise u_t - K x_t pgbench drew.
std::string tell_request(int update, std::span<const EpisodeSpec> specs, std::span<const Trajectory> batch,
                         bool trajectories);
// The reply to tell and nothing else: {}
void parse_ack(const std::string& line);

std::string incumbent_request(int episode);
// {"params": [...]}: the gains to test now.
Vec parse_incumbent(const std::string& line, std::size_t gains);

// The last request: the final test cost and the episodes trained; the client then exits 0.
std::string done_request(int episodes, double final_cost);

}  // namespace pgbench::external
