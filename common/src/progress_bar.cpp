#include "demfdm/common/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

namespace demfdm {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  if (seconds < 60.0) return fmt::format("{:.1f}s", seconds);
  const auto total = static_cast<std::uint64_t>(std::llround(seconds));
  const std::uint64_t days = total / 86400;
  const std::uint64_t hours = (total % 86400) / 3600;
  const std::uint64_t minutes = (total % 3600) / 60;
  const std::uint64_t secs = total % 60;
  if (days > 0) return fmt::format("{}d{:02d}h", days, hours);
  if (hours > 0) return fmt::format("{}h{:02d}m{:02d}s", hours, minutes, secs);
  return fmt::format("{}m{:02d}s", minutes, secs);
}

namespace {

std::string format_rate(double rate) {
  if (!std::isfinite(rate)) return "?";
  if (rate >= 1e6) return fmt::format("{:.2f}M", rate / 1e6);
  if (rate >= 1e4) return fmt::format("{:.1f}k", rate / 1e3);
  if (rate >= 100) return fmt::format("{:.0f}", rate);
  return fmt::format("{:.3g}", rate);
}

}  // namespace

ProgressBar::ProgressBar(std::uint64_t total, ProgressOptions options)
    : total_(total), options_(std::move(options)) {
  if (!options_.clock) {
    options_.clock = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    };
  }
  if (options_.stream == nullptr) options_.quiet = true;
  interactive_ = options_.interactive.value_or(options_.stream != nullptr && ::isatty(::fileno(options_.stream)) == 1);
  start_time_ = options_.clock();
  last_draw_time_ = start_time_;
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::uint64_t done) {
  if (options_.quiet || finished_) return;
  last_done_ = std::min(done, total_);
  const double now = options_.clock();
  if (interactive_) {
    if (now - last_draw_time_ >= options_.redraw_interval_s) draw(last_done_, now, false);
    return;
  }
  const double fraction = total_ > 0 ? static_cast<double>(last_done_) / static_cast<double>(total_) : 1.0;
  // Fraction steps counted as integers (with a little slack for rounding: 3 * 0.1 > 0.3 in binary).
  const double step = options_.plain_fraction_step > 0.0 ? std::floor(fraction / options_.plain_fraction_step + 1e-9)
                                                          : 0.0;
  const bool fraction_due = step > last_plain_step_ && fraction < 1.0;
  const bool time_due = options_.plain_interval_s > 0.0 && now - last_draw_time_ >= options_.plain_interval_s;
  if (fraction_due || time_due) {
    draw(last_done_, now, false);
    last_plain_step_ = std::max(last_plain_step_, step);
  }
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (options_.quiet) return;
  draw(last_done_, options_.clock(), true);
}

void ProgressBar::break_line() {
  if (options_.quiet || !interactive_ || !line_open_) return;
  std::fputc('\n', options_.stream);
  std::fflush(options_.stream);
  line_open_ = false;
}

void ProgressBar::draw(std::uint64_t done, double now, bool final_line) {
  const double elapsed = std::max(0.0, now - start_time_);
  const double fraction = total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : std::nan("");
  const double eta = done > 0 && done < total_ ? elapsed * static_cast<double>(total_ - done) / static_cast<double>(done)
                     : done >= total_         ? 0.0
                                              : std::nan("");
  std::string line;
  if (interactive_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(std::floor(fraction * kWidth));
    line = fmt::format("\r{} [{}{}] {:5.1f}% {}/{} {} {}/s elapsed {} ETA {}\x1b[K", options_.label,
                       std::string(static_cast<std::size_t>(filled), '#'),
                       std::string(static_cast<std::size_t>(kWidth - filled), '-'), 100.0 * fraction, done, total_,
                       options_.unit, format_rate(rate), format_duration(elapsed), format_duration(eta));
    if (final_line) line += "\n";
    line_open_ = !final_line;
  } else {
    line = fmt::format("{}: {:5.1f}% {}/{} {} {}/s elapsed {} ETA {}\n", options_.label, 100.0 * fraction, done,
                       total_, options_.unit, format_rate(rate), format_duration(elapsed), format_duration(eta));
  }
  std::fputs(line.c_str(), options_.stream);
  std::fflush(options_.stream);
  last_draw_time_ = now;
  ++draw_count_;
}

}  // namespace demfdm
