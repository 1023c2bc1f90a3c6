#pragma once
// Walks a command line one argument at a time, the way every smcpc program
// reads it: `--flag value` and `--flag=value` are the same, anything else is
// a plain argument. Shared by the `smcpc` subcommands and the daemons.

#include <string>

namespace smcpc::service {

/// Thrown for a malformed command line; the message says what was expected.
struct UsageError {
  std::string message;
};

class ArgWalker {
 public:
  ArgWalker(int argc, char** argv, int first) : argc_(argc), argv_(argv), i_(first - 1) {}

  /// Moves to the next argument; false after the last. arg() is then the
  /// flag without any "=value" part.
  bool next() {
    if (++i_ >= argc_) return false;
    arg_ = argv_[i_];
    const auto eq = arg_.find('=');
    inline_ = arg_.rfind("--", 0) == 0 && eq != std::string::npos;
    if (inline_) {
      value_ = arg_.substr(eq + 1);
      arg_ = arg_.substr(0, eq);
    }
    return true;
  }
  const std::string& arg() const { return arg_; }
  /// The flag's value: after '=', or the next argument. Throws UsageError
  /// when there is none.
  std::string value() {
    if (inline_) return value_;
    if (i_ + 1 >= argc_) throw UsageError{arg_ + " needs a value"};
    return argv_[++i_];
  }

 private:
  int argc_;
  char** argv_;
  int i_;
  std::string arg_, value_;
  bool inline_ = false;
};

}  // namespace smcpc::service
