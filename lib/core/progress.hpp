// A one-line terminal progress bar: "[#####.....] 512/1000 loss 0.0123 1.2 s left".
// Writes to stderr; redraws in place on a terminal. Into a file or a pipe it prints a line every
// tenth of the work, or (Piped::FinishOnly, for a bar per epoch) only the finishing line.
#pragma once
#include <chrono>
#include <string>

namespace cslens {

class Progress {
 public:
  enum class Piped { Tenths, FinishOnly };
  Progress(std::string label, long total, bool enabled = true, Piped piped = Piped::Tenths);
  void update(long done, const std::string& status = "");  // status e.g. "loss 0.0123"
  void finish(const std::string& status = "");

 private:
  std::string label_;
  long total_;
  bool enabled_, tty_;
  Piped piped_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

std::string format_seconds(double s);  // "42 s", "3 min 05 s", "1 h 02 min"

}  // namespace cslens
