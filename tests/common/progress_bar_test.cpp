#include "demfdm/common/progress_bar.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace demfdm {
namespace {

// Captures what a ProgressBar prints, driven by a simulated clock.
class ProgressCapture {
 public:
  ProgressCapture() : stream_(std::tmpfile()) {}
  ~ProgressCapture() { std::fclose(stream_); }
  std::FILE* stream() const { return stream_; }
  std::string text() const {
    std::fflush(stream_);
    std::rewind(stream_);
    std::string out;
    char buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, stream_)) > 0) out.append(buffer, n);
    return out;
  }

 private:
  std::FILE* stream_;
};

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

ProgressOptions options_for(const ProgressCapture& capture, double* clock, bool interactive) {
  ProgressOptions options;
  options.label = "dem";
  options.stream = capture.stream();
  options.interactive = interactive;
  options.clock = [clock] { return *clock; };
  return options;
}

TEST(ProgressBar, PlainOutputPrintsEveryTenPercent) {
  ProgressCapture capture;
  double now = 0.0;
  {
    ProgressBar bar(1000, options_for(capture, &now, false));
    for (std::uint64_t i = 1; i <= 1000; ++i) {
      now += 0.01;  // 100 cycles/s, 10 s in all: never reaches the 60 s time step
      bar.update(i);
    }
    bar.finish();
    EXPECT_EQ(bar.draw_count(), 10u);  // 10 %, ..., 90 % and the final line
  }
  const std::string text = capture.text();
  EXPECT_EQ(count_of(text, "\n"), 10u);
  EXPECT_EQ(count_of(text, "\r"), 0u);
  EXPECT_NE(text.find("dem:  50.0% 500/1000 cycles 100/s elapsed 5.0s ETA 5.0s\n"), std::string::npos) << text;
  // 3 * 0.1 and 7 * 0.1 round above 0.3 and 0.7: the lines must still come at exactly 30 % and 70 %.
  EXPECT_NE(text.find("dem:  30.0% 300/1000"), std::string::npos) << text;
  EXPECT_NE(text.find("dem:  70.0% 700/1000"), std::string::npos) << text;
  EXPECT_NE(text.find("dem: 100.0% 1000/1000 cycles 100/s elapsed 10.0s ETA 0.0s\n"), std::string::npos) << text;
}

TEST(ProgressBar, PlainOutputAlsoPrintsOnTheTimeInterval) {
  ProgressCapture capture;
  double now = 0.0;
  auto options = options_for(capture, &now, false);
  options.plain_interval_s = 30.0;
  ProgressBar bar(1000, options);
  // 1 cycle every 1 s: 1000 s in all. Time lines every 30 s plus fraction lines every 100 cycles.
  for (std::uint64_t i = 1; i <= 1000; ++i) {
    now += 1.0;
    bar.update(i);
  }
  bar.finish();
  EXPECT_GE(bar.draw_count(), 1000u / 30u);
  EXPECT_LE(bar.draw_count(), 1000u / 30u + 10u + 1u);
}

TEST(ProgressBar, InteractiveRedrawsAtMostFourTimesASecond) {
  ProgressCapture capture;
  double now = 0.0;
  ProgressBar bar(100000, options_for(capture, &now, true));
  for (std::uint64_t i = 1; i <= 100000; ++i) {
    now += 1e-4;  // 10 s simulated
    bar.update(i);
  }
  bar.finish();
  // 10 s / 0.25 s = 40 redraws (one fewer when rounding lands just short) plus the final line.
  EXPECT_GE(bar.draw_count(), 40u);
  EXPECT_LE(bar.draw_count(), 41u);
  const std::string text = capture.text();
  EXPECT_EQ(count_of(text, "\r"), bar.draw_count());
  EXPECT_EQ(count_of(text, "\n"), 1u);  // only after the final redraw
  EXPECT_NE(text.find("[##############################]"), std::string::npos);
  EXPECT_NE(text.find("10.0k/s"), std::string::npos) << text;
}

TEST(ProgressBar, BreakLineEndsTheBarBeforeOtherOutput) {
  ProgressCapture capture;
  double now = 0.0;
  ProgressBar bar(100, options_for(capture, &now, true));
  bar.break_line();  // nothing drawn yet: nothing to end
  now = 1.0;
  bar.update(10);
  bar.break_line();
  std::fputs("log line\n", capture.stream());
  bar.break_line();  // already ended: no empty line
  now = 2.0;
  bar.update(20);
  bar.finish();
  const std::string text = capture.text();
  EXPECT_NE(text.find("\x1b[K\nlog line\n\r"), std::string::npos) << text;
  EXPECT_EQ(count_of(text, "\n"), 3u);
}

TEST(ProgressBar, EtaIsLinearExtrapolation) {
  ProgressCapture capture;
  double now = 0.0;
  auto options = options_for(capture, &now, false);
  options.unit = "steps";
  ProgressBar bar(400, options);
  now = 120.0;
  bar.update(100);  // 25 % after 2 minutes: 6 minutes to go
  const std::string text = capture.text();
  EXPECT_NE(text.find("dem:  25.0% 100/400 steps 0.833/s elapsed 2m00s ETA 6m00s"), std::string::npos) << text;
}

TEST(ProgressBar, QuietPrintsNothing) {
  ProgressCapture capture;
  double now = 0.0;
  auto options = options_for(capture, &now, false);
  options.quiet = true;
  {
    ProgressBar bar(10, options);
    for (std::uint64_t i = 1; i <= 10; ++i) bar.update(i);
  }
  EXPECT_EQ(capture.text(), "");
}

TEST(ProgressBar, DestructorPrintsFinalLineOnce) {
  ProgressCapture capture;
  double now = 0.0;
  {
    ProgressBar bar(0, options_for(capture, &now, false));
    bar.finish();
    bar.finish();
  }
  EXPECT_EQ(count_of(capture.text(), "\n"), 1u);
}

TEST(FormatDuration, ShortHumanForms) {
  EXPECT_EQ(format_duration(3.24), "3.2s");
  EXPECT_EQ(format_duration(245.0), "4m05s");
  EXPECT_EQ(format_duration(3723.0), "1h02m03s");
  EXPECT_EQ(format_duration(2 * 86400.0 + 3 * 3600.0 + 59.0), "2d03h");
  EXPECT_EQ(format_duration(std::nan("")), "?");
  EXPECT_EQ(format_duration(-1.0), "?");
}

}  // namespace
}  // namespace demfdm
