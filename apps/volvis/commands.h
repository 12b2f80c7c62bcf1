// Each subcommand of `volvis` registers itself on the application from its own file.
#pragma once

#include <CLI/CLI.hpp>

namespace volvis::cli {

void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_quality_command(CLI::App& app);

}  // namespace volvis::cli
