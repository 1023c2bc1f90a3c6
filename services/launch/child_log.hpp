#pragma once
// Where the output of one child goes: its log file, appended to across
// restarts and runs, and a console copy with every line prefixed "[name] ".

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "unique_fd.hpp"

namespace smcpc::launch {

/// Cuts a byte stream into lines (without their '\n'). A line longer than
/// `max_line` bytes is passed on in pieces of that length, so a child that
/// never writes a newline cannot grow the buffer without bound.
class LineSplitter {
 public:
  using LineFn = std::function<void(std::string_view)>;
  explicit LineSplitter(std::size_t max_line = 64 * 1024);

  /// Calls `line` for every line completed by `data`.
  void feed(std::string_view data, const LineFn& line);
  /// Calls `line` for what is left without a newline, if anything.
  void finish(const LineFn& line);

 private:
  std::string partial_;
  std::size_t max_line_;
};

class ChildLog {
 public:
  /// Opens (creates) `file` for appending. Throws std::system_error naming
  /// the file. `console` may be null; it must outlive this object.
  ChildLog(std::filesystem::path file, std::string name, std::ostream* console);

  /// Bytes read from the child's pipe: every completed line goes to the
  /// file, and to the console as "[name] line".
  void output(std::string_view data);
  /// The child's output has ended (EOF, or the child was reaped): a final
  /// line without newline is written as a line.
  void end_of_output();
  /// A line from the supervisor itself, in the file only:
  /// "-- supervisor 2024-05-01T12:00:00.123Z: text".
  void note(std::string_view text);

  const std::filesystem::path& path() const { return path_; }
  /// Writes to the file that failed (disk full, ...); never thrown.
  std::uint64_t write_errors() const { return write_errors_; }

 private:
  void line(std::string_view text);
  void write_file(std::string_view text);

  std::filesystem::path path_;
  std::string name_;
  std::ostream* console_;
  UniqueFd fd_;
  LineSplitter splitter_;
  std::string buffer_;
  std::uint64_t write_errors_ = 0;
};

}  // namespace smcpc::launch
