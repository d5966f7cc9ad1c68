#pragma once
// An external method (issue 27): any program that speaks the JSON-lines protocol of
// methods/external_protocol.hpp proposes the candidates of each update and learns from their
// returns, while pgbench keeps the plant, the protocol, the random streams and the tests. One
// program per repeat, started by reset() and ended by finish() or the method's destruction
// (its whole process group, reaped). A program that breaks the protocol or cannot be reached
// ends only its own repeat, with a fault() that names the repeat, the reply and what was wrong.
#include <memory>
#include <string>

#include "config/core_config.hpp"
#include "config/visitor.hpp"
#include "methods/method.hpp"
#include "plant/plant.hpp"
#include "policy/linear_policy.hpp"

namespace pgbench {

struct ExternalConfig {
  std::string command;      // a shell command line, run with /bin/sh -c in pgbench's current folder
  double timeout = 60.0;    // seconds, the longest wait for each reply (and for the exit after done)
  std::string args = "{}";  // a JSON object, passed to the program verbatim in its init request
};

inline void describe(ExternalConfig& c, ConfigVisitor& v) {
  v.text("command", c.command,
         "the program, a command line run with /bin/sh -c in the current folder, once per repeat; it speaks the "
         "protocol of docs/external-methods.md on its stdin and stdout (its stderr goes to pgbench's log)");
  v.field("timeout", c.timeout, "s", "the longest wait for each reply of the program (and for its exit after done)",
          Range::closed(0.001, 86400.0));
  v.object("args", c.args,
           "the program's own settings, passed verbatim as the init request's args (a sweep may tune them: "
           "--set estimator.external.args.step=0.01,0.02)");
}

// The method: the program's candidates, protocol.episodes_per_update of them per update.
std::unique_ptr<Method> make_external_method(const CoreConfig& core, const ExternalConfig& c, const Plant& plant,
                                             const ParamLayout& layout);
// Checks: a command is given (ConfigError naming /estimator/external/command).
void validate_external(const ExternalConfig& c);

}  // namespace pgbench
