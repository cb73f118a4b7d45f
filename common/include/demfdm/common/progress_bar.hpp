#pragma once
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>

namespace demfdm {

struct ProgressOptions {
  std::string label = "run";        // shown first, e.g. "dem"
  std::string unit = "cycles";      // rate unit: "1234 cycles/s"
  bool quiet = false;               // print nothing at all
  std::FILE* stream = stderr;
  std::optional<bool> interactive;  // override TTY detection (tests); default: isatty(stream)
  double redraw_interval_s = 0.25;  // interactive: at most ~4 redraws per second
  double plain_fraction_step = 0.1; // non-interactive: a line every 10 % ...
  double plain_interval_s = 60.0;   // ... or every minute, whichever comes first
  std::function<double()> clock;    // seconds, monotonic; default std::chrono::steady_clock (tests inject one)
};

// Progress display for long runs: fraction done, rate, elapsed time and ETA.
// On a terminal it redraws one line in place ("\r") at most every redraw_interval_s; otherwise (log files,
// CI) it prints a plain line at each plain_fraction_step of progress or every plain_interval_s, so logs stay
// short and readable. update() is cheap enough to call every cycle (one clock read, no output most calls).
class ProgressBar {
 public:
  ProgressBar(std::uint64_t total, ProgressOptions options = {});
  ~ProgressBar();  // finish() if not done
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(std::uint64_t done);
  // Prints the final state (with a newline on a terminal). Idempotent.
  void finish();

  // Call before writing anything else (a log line) to the same stream: on a terminal, ends the bar's line so
  // the text does not land inside it; the next redraw starts a fresh bar line. No-op in plain mode.
  void break_line();

  // Number of lines/redraws printed so far (for tests and to check the throttling).
  std::uint64_t draw_count() const { return draw_count_; }

 private:
  void draw(std::uint64_t done, double now, bool final_line);

  std::uint64_t total_;
  ProgressOptions options_;
  bool interactive_ = false;
  bool finished_ = false;
  bool line_open_ = false;  // interactive: the cursor is at the end of a drawn bar
  double start_time_ = 0.0;
  double last_draw_time_ = 0.0;
  double last_plain_step_ = 0.0;  // plain mode: index of the last fraction step printed
  std::uint64_t last_done_ = 0;
  std::uint64_t draw_count_ = 0;
};

// "3.2s", "4m05s", "1h02m03s", "2d03h": short human durations for ETA and elapsed time ("?" for non-finite).
std::string format_duration(double seconds);

}  // namespace demfdm
