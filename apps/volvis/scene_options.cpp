#include "scene_options.h"

#include "volvis/scene/scene_overrides.h"
#include "volvis/util/error.h"

namespace volvis::cli {

namespace {

// Whether the parameter is a switch that is on by default, which takes a second flag,
// --no-NAME, to turn it off.
bool on_by_default(const SceneParameter& p) {
    return p.holds<bool>() && p.default_value<bool>();
}

// The option's help: the table's line, what it accepts and the default. A switch turns
// its field on (or, as --no-NAME, off), so it says only whether it is on by default.
std::string help_of(const SceneParameter& p) {
    if (p.holds<bool>())
        return on_by_default(p) ? str_cat(p.help, " (default)") : std::string(p.help);
    // A flag cannot give null, so an optional number accepts what its bounds do.
    std::string accepted =
        p.holds<std::optional<float>>() ? p.bounds.to_string() : accepted_values(p);
    return str_cat(p.help, ": ", accepted, ", default ", default_text(p));
}

}  // namespace

void SceneOptions::add_to(CLI::App& command) {
    std::size_t count = 0;
    for (const SceneParameter& p : scene_parameters()) count += !p.flag.empty();
    flags_.assign(count, Flag{});  // sized once: the options hold references into it
    auto flag = flags_.begin();
    for (const SceneParameter& p : scene_parameters()) {
        if (p.flag.empty()) continue;
        flag->parameter = &p;
        std::string name(p.flag), help = help_of(p);
        if (p.holds<bool>()) {
            command.add_flag(name, flag->on, help);
            if (on_by_default(p))
                command.add_flag(str_cat("--no-", name.substr(2)), flag->off,
                                 str_cat("Turn ", name, " off"));
        } else if (p.holds<float>() || p.holds<std::optional<float>>())
            command.add_option(name, flag->number, help);
        else if (p.holds<std::vector<ClipPlane>>())
            command.add_option(name, flag->texts, help)->take_all()->expected(1);
        else
            command.add_option(name, flag->text, help);
        ++flag;
    }
    command.add_option("--size", size_,
                       str_cat("Image size: N (square) or WxH, each ",
                               accepted_values(scene_parameter("image.width")),
                               ", default square and the volume's diagonal in voxels"));
}

nlohmann::json SceneOptions::overrides() const {
    nlohmann::json patch = nlohmann::json::object();
    for (const Flag& flag : flags_) {
        if (flag.on && flag.off)
            throw Error(str_cat("--no-", flag.parameter->flag.substr(2)),
                        str_cat("contradicts ", flag.parameter->flag));
        add_scene_override(patch, *flag.parameter,
                           {flag.number,
                            flag.on    ? std::optional(true)
                            : flag.off ? std::optional(false)
                                       : std::nullopt,
                            flag.text, flag.texts});
    }
    if (size_) add_size_override(patch, *size_);
    return patch;
}

}  // namespace volvis::cli
