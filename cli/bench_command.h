// `kaiten bench`: the standard workload of ../shared/bench/README.md ("rotating torus").
#pragma once

namespace CLI {
class App;
}

namespace kaiten::cli {
void add_bench_command(CLI::App& app);
}
