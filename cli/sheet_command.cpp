#include "sheet_command.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "print.h"
#include "renderer/draw/sheets.h"
#include "renderer/io/errors.h"
#include "renderer/io/files.h"

namespace kaiten::cli {

void add_sheet_command(CLI::App& app) {
  auto which = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto* sheet = app.add_subcommand("sheet", "Draw a reference sheet of every mark or every text style");
  sheet->add_option("which", *which, "marks or labels")->required()->check(CLI::IsMember({"marks", "labels"}));
  sheet->add_option("-o,--output", *output, "The PNG to write (its folder must exist)")->required();
  sheet->callback([which, output] {
    const std::filesystem::path out(*output);
    Outputs outputs;  // checked before drawing
    try {
      outputs.plan(out);
      require_png_name(out);
    } catch (const FileError& e) {
      throw InputError(std::string("-o ") + e.what());
    }
    const Image img = *which == "marks" ? mark_sheet() : label_sheet();
    write_png(outputs, out, img);
    std::cout << "wrote " << printable(out.string()) << " (" << img.width << "x" << img.height << ")\n";
  });
}

}  // namespace kaiten::cli
