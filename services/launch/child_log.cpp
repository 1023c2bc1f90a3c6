#include "child_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <ctime>
#include <system_error>

namespace smcpc::launch {

LineSplitter::LineSplitter(std::size_t max_line) : max_line_(max_line == 0 ? 1 : max_line) {}

void LineSplitter::feed(std::string_view data, const LineFn& line) {
  while (!data.empty()) {
    const auto newline = data.find('\n');
    const auto take = newline == std::string_view::npos ? data.size() : newline;
    const auto room = max_line_ - partial_.size();
    if (take > room || (take == room && newline != std::string_view::npos)) {
      // The line reaches max_line: pass on a full piece, keep the rest.
      partial_.append(data.substr(0, room));
      line(partial_);
      partial_.clear();
      data.remove_prefix(take == room ? room + 1 : room);
      continue;
    }
    partial_.append(data.substr(0, take));
    if (newline == std::string_view::npos) return;
    line(partial_);
    partial_.clear();
    data.remove_prefix(take + 1);
  }
}

void LineSplitter::finish(const LineFn& line) {
  if (partial_.empty()) return;
  line(partial_);
  partial_.clear();
}

ChildLog::ChildLog(std::filesystem::path file, std::string name, std::ostream* console)
    : path_(std::move(file)), name_(std::move(name)), console_(console) {
  fd_.reset(::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644));
  if (!fd_) {
    throw std::system_error(errno, std::generic_category(),
                            "cannot open log file " + path_.string() + " of \"" + name_ + "\"");
  }
}

void ChildLog::output(std::string_view data) {
  splitter_.feed(data, [this](std::string_view l) { line(l); });
  if (console_ != nullptr) console_->flush();
}

void ChildLog::end_of_output() {
  splitter_.finish([this](std::string_view l) { line(l); });
  if (console_ != nullptr) console_->flush();
}

void ChildLog::line(std::string_view text) {
  write_file(text);
  if (console_ != nullptr) *console_ << '[' << name_ << "] " << text << '\n';
}

namespace {

// "2024-05-01T12:00:00.123Z"
std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()) %
                  std::chrono::seconds(1);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char text[32];
  const auto n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  std::string out(text, n);
  const auto millis = std::to_string(ms.count());
  out += '.';
  out.append(3 - millis.size(), '0');
  out += millis;
  out += 'Z';
  return out;
}

}  // namespace

void ChildLog::note(std::string_view text) {
  std::string l = "-- supervisor " + utc_now() + ": ";
  l += text;
  write_file(l);
}

void ChildLog::write_file(std::string_view text) {
  // One write() per line: lines stay whole in the file even when read while
  // the run goes on.
  buffer_.assign(text);
  buffer_ += '\n';
  std::string_view rest = buffer_;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd_.get(), rest.data(), rest.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ++write_errors_;
      return;
    }
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
}

}  // namespace smcpc::launch
