// For files_test.cpp: two threads make and commit temporaries in FOLDER as fast as they can,
// through the one writer, until a signal ends the process; the main thread blocks no signal
// and waits, so a signal is taken there while the writers are mid-way. Writes one byte to
// stdout once both writers have committed a file.
//   temporaries_stress FOLDER
#include <unistd.h>

#include <atomic>
#include <string>
#include <thread>

#include "renderer/io/files.h"

int main(int argc, char** argv) {
  if (argc != 2) return 64;
  const std::filesystem::path folder = argv[1];
  std::atomic<int> started{0};
  const auto writer = [&](int k) {
    try {
      for (long i = 0;; ++i) {
        kaiten::Outputs outputs;
        outputs.write(folder / ("w" + std::to_string(k) + "-" + std::to_string(i % 4) + ".bin"), std::string_view("x"));
        if (i == 0) ++started;
      }
    } catch (const kaiten::FileError&) {  // refused once a signal is ending the process, as a job's thread stops
      for (;;) ::pause();
    }
  };
  std::thread a(writer, 0), b(writer, 1);
  while (started.load() < 2) std::this_thread::yield();
  if (::write(1, "r", 1) != 1) return 1;
  for (;;) ::pause();  // signals are taken here
}
