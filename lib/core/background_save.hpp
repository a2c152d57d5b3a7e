// One save at a time on a thread of its own, so that training goes on while its checkpoint is
// written: a CAE checkpoint is 41 MB, and writing it with its fsync and rename took 60 to 90 ms of
// each 4.5 s epoch with both training threads waiting.
//
// The file on disk is always a whole checkpoint (the save itself is atomic, core/atomic_file): the
// one before while the next is being written. A save's error is rethrown by the next call of
// wait() or start(), so a full disk still stops the command with its message.
#pragma once
#include <exception>
#include <functional>
#include <thread>

namespace cslens {

class BackgroundSave {
 public:
  BackgroundSave() = default;
  BackgroundSave(const BackgroundSave&) = delete;
  BackgroundSave& operator=(const BackgroundSave&) = delete;
  ~BackgroundSave();  // waits for the save under way; its error, if any, is dropped (call wait())

  // Waits for the save under way (rethrowing its error), then runs `save` on the thread.
  void start(std::function<void()> save);
  // Waits for the save under way; rethrows its error.
  void wait();

 private:
  std::thread thread_;
  std::exception_ptr error_;
};

}  // namespace cslens
