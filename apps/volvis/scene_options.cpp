#include "scene_options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string_view>

#include "volvis/util/error.h"

namespace volvis::cli {

namespace {

std::vector<float> parse_numbers(std::string_view option, std::string_view text,
                                 char separator, std::size_t count) {
    std::vector<float> numbers;
    while (true) {
        std::size_t end = text.find(separator);
        std::string_view item = text.substr(0, end);
        float value = 0.f;
        auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (ec != std::errc() || ptr != item.data() + item.size() || item.empty())
            throw Error(option, str_cat("'", text, "' is not ", count,
                                        " numbers separated by '", separator, "'"));
        numbers.push_back(value);
        if (end == std::string_view::npos) break;
        text.remove_prefix(end + 1);
    }
    if (numbers.size() != count)
        throw Error(option,
                    str_cat("expected ", count, " numbers, got ", numbers.size()));
    return numbers;
}

// The option's help: the table's line, what it accepts and the default. A switch only
// turns its field on, so it says neither.
std::string help_of(const SceneParameter& p) {
    if (p.holds<bool>()) return std::string(p.help);
    // A flag cannot give null, so an optional number accepts what its bounds do.
    std::string accepted =
        p.holds<std::optional<float>>() ? p.bounds.to_string() : accepted_values(p);
    return str_cat(p.help, ": ", accepted, ", default ", default_text(p));
}

nlohmann::json::json_pointer pointer_of(std::string_view path) {
    std::string pointer = str_cat("/", path);
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    return nlohmann::json::json_pointer(pointer);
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
        if (p.holds<bool>())
            command.add_flag(name, flag->on, help);
        else if (p.holds<float>() || p.holds<std::optional<float>>())
            command.add_option(name, flag->number, help);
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
        const SceneParameter& p = *flag.parameter;
        nlohmann::json::json_pointer at = pointer_of(p.path);
        if (flag.on) patch[at] = true;
        if (flag.number) patch[at] = *flag.number;
        if (!flag.text) continue;
        if (p.holds<Rgb>())
            patch[at] = parse_numbers(p.flag, *flag.text, ',', 3);
        else if (p.holds<Rgba>())
            patch[at] = parse_numbers(p.flag, *flag.text, ',', 4);
        else
            patch[at] = *flag.text;  // a name
    }
    if (size_) {
        bool square = size_->find('x') == std::string::npos;
        std::vector<float> wh = square ? parse_numbers("--size", *size_, 'x', 1)
                                       : parse_numbers("--size", *size_, 'x', 2);
        for (float v : wh)
            if (v != std::floor(v))
                throw Error("--size", str_cat("'", *size_, "' is not whole pixels"));
        patch[pointer_of("image.width")] = int(wh[0]);
        patch[pointer_of("image.height")] = int(wh[square ? 0 : 1]);
    }
    return patch;
}

}  // namespace volvis::cli
