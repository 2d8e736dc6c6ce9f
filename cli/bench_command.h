// `kaiten bench`: the standard workload, "a rotating torus" (README.md, "kaiten bench").
#pragma once

namespace CLI {
class App;
}

namespace kaiten::cli {
void add_bench_command(CLI::App& app);
}
