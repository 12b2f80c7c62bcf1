#include "volvis/viewer/input_script.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "volvis/util/error.h"

namespace volvis::viewer {

namespace {

int parse_button(const std::string& name) {
    if (name == "left") return 0;
    if (name == "right") return 1;
    if (name == "middle") return 2;
    throw Error(str_cat("unknown button '", name, "' (known: left, right, middle)"));
}

// "ctrl+shift+z": modifiers, then one letter.
void parse_chord(const std::string& chord, InputEvent& event) {
    std::string rest = chord;
    for (std::size_t plus; (plus = rest.find('+')) != std::string::npos;
         rest = rest.substr(plus + 1)) {
        std::string modifier = rest.substr(0, plus);
        if (modifier == "ctrl")
            event.ctrl = true;
        else if (modifier == "shift")
            event.shift = true;
        else
            throw Error(
                str_cat("unknown modifier '", modifier, "' (known: ctrl, shift)"));
    }
    if (rest.size() != 1 || rest[0] < 'a' || rest[0] > 'z')
        throw Error(
            str_cat("key: expected a letter a-z after the modifiers in '", chord, "'"));
    event.name = rest;
}

InputEvent parse_line(std::istringstream& words) {
    std::string command;
    words >> command;
    InputEvent event;
    auto expect = [&](bool ok, const char* what) {
        if (!ok || words.fail()) throw Error(str_cat(command, ": expected ", what));
    };
    if (command == "move") {
        event.kind = InputEvent::Kind::Move;
        words >> event.name >> event.x >> event.y;
        expect(std::isfinite(event.x) && std::isfinite(event.y), "REGION X Y");
    } else if (command == "press" || command == "release") {
        event.kind =
            command == "press" ? InputEvent::Kind::Press : InputEvent::Kind::Release;
        std::string button;
        words >> button;
        expect(true, "BUTTON");
        event.button = parse_button(button);
    } else if (command == "wheel") {
        event.kind = InputEvent::Kind::Wheel;
        words >> event.amount;
        expect(std::isfinite(event.amount), "CLICKS");
    } else if (command == "panel") {
        event.kind = InputEvent::Kind::Panel;
        words >> event.name;
        expect(true, "NAME");
    } else if (command == "wait") {
        event.kind = InputEvent::Kind::Wait;
        words >> event.amount;
        expect(event.amount >= 0.f && event.amount == std::floor(event.amount),
               "a whole number of FRAMES");
    } else if (command == "drop" || command == "save") {
        event.kind = command == "drop" ? InputEvent::Kind::Drop : InputEvent::Kind::Save;
        words >> event.name;
        expect(true, "FILE");
    } else if (command == "key") {
        event.kind = InputEvent::Kind::Key;
        std::string chord;
        words >> chord;
        expect(true, "CHORD");
        parse_chord(chord, event);
    } else {
        throw Error(str_cat(
            "unknown event '", command,
            "' (known: move, press, release, wheel, panel, wait, drop, key, save)"));
    }
    std::string extra;
    if (words >> extra) throw Error(str_cat(command, ": unexpected '", extra, "'"));
    return event;
}

}  // namespace

std::vector<InputEvent> parse_input_script(const std::string& text,
                                           const std::string& source) {
    std::vector<InputEvent> events;
    std::istringstream lines(text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        std::string first;
        if (!(words >> first)) continue;
        words.seekg(0);
        try {
            events.push_back(parse_line(words));
        } catch (const Error& e) {
            throw Error(str_cat(source, ":", number), e.what());
        }
    }
    return events;
}

std::vector<InputEvent> read_input_script(const std::string& path) {
    std::ifstream file(path);
    if (!file) throw Error(path, "cannot open the input script");
    std::stringstream text;
    text << file.rdbuf();
    return parse_input_script(text.str(), path);
}

std::optional<InputEvent> InputPlayer::next_frame() {
    if (waiting_ > 0) {
        --waiting_;
        return std::nullopt;
    }
    if (next_ >= events_.size()) return std::nullopt;
    InputEvent event = events_[next_++];
    if (event.kind == InputEvent::Kind::Wait) {
        waiting_ = int(event.amount) - 1;
        return std::nullopt;
    }
    return event;
}

}  // namespace volvis::viewer
