// The command-line flags that override a scene, made from the table of scene parameters
// (volvis/scene/scene_parameters.h): each entry with a flag becomes an option whose help
// gives the values it accepts and its default, plus --size for the image's width and
// height together.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "volvis/scene/scene_parameters.h"

namespace volvis::cli {

class SceneOptions {
  public:
    // Adds the flags to `command`; call once.
    void add_to(CLI::App& command);
    // The flags given, as a JSON patch for scene_from_json, so that the flags are checked
    // by exactly the rules that apply to scene files. Throws Error naming the flag whose
    // text is malformed (--size, --iso-color), or a --no-NAME given with --NAME.
    nlohmann::json overrides() const;

  private:
    struct Flag {
        const SceneParameter* parameter = nullptr;
        std::optional<float> number;      // number fields
        std::optional<std::string> text;  // names, colours and the crop box
        std::vector<std::string> texts;   // a flag given once per element
        bool on = false;                  // switches
        bool off = false;                 // --no-NAME, for switches on by default
    };
    std::vector<Flag> flags_;
    std::optional<std::string> size_;
};

}  // namespace volvis::cli
