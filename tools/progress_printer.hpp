#pragma once
// Progress on stderr for the command-line tools: silent during the first second of a run, then
// "stage  percent  rate" at most four times a second (one line every few seconds when stderr is
// not a terminal).
#include <chrono>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "convect/core/progress.hpp"

namespace convect::tools {

class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool enabled)
      : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0), start_(Clock::now()), last_(start_) {}

  ~ProgressPrinter() { end_line(); }

  /// Reports `p`; `unit` names what is counted ("points", "bytes"); `detail` ends the line. A
  /// total of 0 is unknown: no percent is shown.
  void report(const core::Progress& p, const char* unit, const std::string& detail = {}) {
    if (!enabled_) return;
    const auto now = Clock::now();
    if (stage_ != p.stage) {
      stage_ = p.stage;
      stage_start_ = now;
    }
    const bool finished = p.total != 0 && p.done >= p.total;
    if (now - start_ < std::chrono::seconds(1)) return;
    if (!finished && now - last_ < (tty_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(3000))) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(p.done) / elapsed : 0;
    char percent[16] = "     -";
    if (p.total) std::snprintf(percent, sizeof percent, "%5.1f%%", 100.0 * static_cast<double>(p.done) / static_cast<double>(p.total));
    open_line_ = tty_ && !finished;
    std::fprintf(stderr, "%s%-10s %s  %.3g %s/s%s%s", tty_ ? "\r" : "", p.stage, percent, rate, unit, detail.c_str(),
                 open_line_ ? "" : "\n");
    std::fflush(stderr);
  }

  /// Ends a terminal's progress line left open by a report whose total was not reached.
  void end_line() {
    if (open_line_) std::fputc('\n', stderr);
    open_line_ = false;
  }

  /// Prints a one-line message (a stage without a measurable amount of work), same rules.
  void note(const std::string& text) {
    if (!enabled_ || Clock::now() - start_ < std::chrono::seconds(1)) return;
    end_line();
    std::fprintf(stderr, "%s\n", text.c_str());
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  bool tty_;
  bool open_line_ = false;
  Clock::time_point start_, last_, stage_start_;
  std::string stage_;
};

}  // namespace convect::tools
