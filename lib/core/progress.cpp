#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace cslens {

Progress::Progress(std::string label, long total, bool enabled, Piped piped)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(enabled),
      tty_(isatty(fileno(stderr))), piped_(piped), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

std::string format_seconds(double s) {
  char buf[64];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%d min %02d s", int(s) / 60, int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%d h %02d min", int(s) / 3600, (int(s) % 3600) / 60);
  return buf;
}

void Progress::update(long done, const std::string& status) {
  if (!enabled_ || (!tty_ && piped_ == Piped::FinishOnly)) return;
  auto now = std::chrono::steady_clock::now();
  double elapsed = std::chrono::duration<double>(now - start_).count();
  double frac = double(done) / double(total_);
  int decile = int(frac * 10);
  bool due = tty_ ? std::chrono::duration<double>(now - last_draw_).count() > 0.1 || done >= total_
                  : decile != last_decile_;
  if (!due) return;
  last_draw_ = now;
  last_decile_ = decile;
  double left = done > 0 ? elapsed * (1.0 - frac) / frac : 0.0;
  const int width = 24;
  std::string bar(width, '.');
  for (int i = 0; i < int(frac * width) && i < width; ++i) bar[i] = '#';
  std::fprintf(stderr, "%s%s [%s] %ld/%ld %s %s left%s", tty_ ? "\r" : "", label_.c_str(),
               bar.c_str(), done, total_, status.c_str(), format_seconds(left).c_str(),
               tty_ ? "\x1b[K" : "\n");
  std::fflush(stderr);
}

void Progress::finish(const std::string& status) {
  if (!enabled_) return;
  double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "%s%s done: %ld steps in %s %s%s\n", tty_ ? "\r" : "", label_.c_str(),
               total_, format_seconds(elapsed).c_str(), status.c_str(), tty_ ? "\x1b[K" : "");
}

}  // namespace cslens
