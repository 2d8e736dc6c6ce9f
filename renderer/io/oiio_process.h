// kaiten io: kaiten's side of its OpenImageIO program, kaiten-oiio (oiio_codec.h says why it
// is a program of its own). The program is started on first use and kept for the next file;
// one that crashed, aborted, ran out of processor time or memory, or stopped answering is
// ended, said of the file it was working on, and started again for the next one.
//
// A request is bounded in processor time (kCpuSeconds, in the program) and in wall time (a
// program stopped, or waiting on something for ever, uses no processor time): a minute and 2 s
// more for each MiB it sends, at most 600 s, from the start of its sending to the end of its
// answer. Sending is bounded too: a program that does not read (stopped while kaiten sends it a
// file) is ended at that deadline, as one that does not answer is. KAITEN_OIIO_TIMEOUT=SECONDS
// (1 to 600) sets the wall-time bound of every request instead: more on a slow machine, or a
// few seconds where a test waits for it.
//
// Where it is: KAITEN_OIIO_PROGRAM alone when it is set; else beside an installed kaiten
// (PREFIX/bin/kaiten -> PREFIX/LIBDIR/kaiten/kaiten-oiio), then where this build made it,
// then where it installs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "wire.h"

namespace kaiten::oiio_process {

constexpr int kSocket = 3;                       // the program's end of the socket
constexpr unsigned kCpuSeconds = 300;            // a request's processor time at most
constexpr const char* kHello = "kaiten-oiio 3";  // what the program says first: its name and protocol
constexpr const char* kProgram = "kaiten-oiio";

// One request: `ask` writes it, `take` reads the answer (at most max_answer bytes), throwing
// ImageError for the problem the program answered and wire::WireError for an answer that does
// not add up (the program is then ended). Throws
// ImageError naming `name` when the program cannot be started or ends on this request
// (`doing` is "decoding it" or "encoding it"; `if_crashed` ends that message when it
// crashed or aborted, `otherwise` when it was ended or answered nothing), and
// std::bad_alloc when it ran out of memory (`take` throws it on the program's kOutOfMemory).
void exchange(const std::string& name, const std::string& doing, const std::string& if_crashed, const std::string& otherwise,
              const std::function<void(wire::Out&)>& ask,
              const std::function<void(wire::In&)>& take, std::uint64_t max_answer);

}  // namespace kaiten::oiio_process
