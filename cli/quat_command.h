// `kaiten quat`: a quaternion calculator for readers of the tutorial (the verbs are in
// calc/quat_verbs.h and calc/quat_algebra.h; this is their command line).
#pragma once

namespace CLI {
class App;
}

namespace kaiten::cli {

// Registers `quat` and its verbs on the application.
void add_quat_command(CLI::App& app);

}  // namespace kaiten::cli
