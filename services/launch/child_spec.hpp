#pragma once
// What the supervisor runs: one process of a topology, with its command
// line, the environment it adds, its restart policy and its place in the
// shutdown order.

#include <string>
#include <utility>
#include <vector>

namespace smcpc::launch {

/// The longest back-off before a restart [s].
inline constexpr double max_backoff_s = 30.0;

/// Whether a child that ended is started again.
struct RestartPolicy {
  enum Kind {
    never,       ///< never restarted
    on_failure,  ///< restarted after a non-zero exit, or a death by a signal that
                 ///< stop_all() did not send
  };
  Kind kind = never;
  int max_restarts = 0;    ///< [restarts] >= 0; one more failure and the child has failed
  double backoff_s = 1.0;  ///< [s] >= 0, before the first restart; doubled for each
                           ///< further one, at most max_backoff_s
};

struct ChildSpec {
  /// Unique within a Supervisor; names the log file ('/' becomes '_').
  std::string name;
  /// argv[0] is the program: a path when it contains '/', else looked up in
  /// the PATH of the child's environment (execvp's rules).
  std::vector<std::string> argv;
  /// Added to the launcher's environment, or overriding its entries.
  std::vector<std::pair<std::string, std::string>> env;
  RestartPolicy restart;
  /// stop_all() stops lower orders first; children of equal order together.
  int stop_order = 0;
};

/// The delay before restart number `attempt` (1 for the first) [s]:
/// backoff_s * 2^(attempt - 1), at most max_backoff_s.
double restart_delay_s(const RestartPolicy& policy, int attempt);

/// The log file of a child: "<name with '/' replaced by '_'>.log".
std::string log_file_name(const std::string& child_name);

/// Throws std::invalid_argument, naming the child and the value, when the
/// spec cannot be run: empty name or argv, a NUL byte in a string, an
/// environment name that is empty or contains '=', max_restarts < 0, or a
/// back-off that is negative or not finite.
void validate(const ChildSpec& spec);

/// The command line for messages: arguments joined by spaces, those with
/// spaces, quotes or shell characters (or empty) in double quotes.
std::string quoted_command_line(const std::vector<std::string>& argv);

}  // namespace smcpc::launch
