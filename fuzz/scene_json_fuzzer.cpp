// libFuzzer target for the scene and transfer-function JSON: the input is read as a scene
// file, as a transfer-function file, and, when it parses as plain JSON, given to
// scene_from_json and the 2D transfer-function parser. Each may succeed or throw
// volvis::Error; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "fuzz_input_file.h"
#include "volvis/scene/scene_json.h"
#include "volvis/util/error.h"

namespace {

template <typename F>
void expect_success_or_error(F&& parse) {
    try {
        parse();
    } catch (const volvis::Error&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string path = volvis::fuzz::write_input("input.json", data, size);
    expect_success_or_error([&] { volvis::read_scene_file(path); });
    expect_success_or_error([&] { volvis::read_transfer_function_file(path); });
    nlohmann::json json = nlohmann::json::parse(data, data + size, nullptr,
                                                /*allow_exceptions=*/false);
    if (json.is_discarded()) return 0;
    expect_success_or_error([&] { volvis::scene_from_json(json); });
    expect_success_or_error(
        [&] { volvis::transfer_function_2d_from_json(json, "fuzz"); });
    return 0;
}
