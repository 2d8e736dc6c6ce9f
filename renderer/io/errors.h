// kaiten: the two errors every library and the command share besides FileError
// (files.h) and scenes::SceneError. Their messages are written for the person who gave
// the value: they name it and say what is wrong.
#pragma once

#include <stdexcept>
#include <string>

namespace kaiten {

// A value given is not one kaiten takes (an option, a range, a size); the command exits 64.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A job that cannot go ahead, or that failed, with the exit code a command gives it: 1 for
// most; 4 for an image kaiten diff cannot read, as idiff's.
struct CommandError : std::runtime_error {
  CommandError(int code, const std::string& message) : std::runtime_error(message), exit_code(code) {}
  int exit_code;
};

}  // namespace kaiten
