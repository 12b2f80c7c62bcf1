// InputScript: scripted mouse input for `volvis view --replay`, so that tests can drive
// the viewer as a user would. One event a line, `#` starts a comment:
//
//   move REGION X Y     put the mouse at (X, Y) in [0, 1]^2 of a named region of the window
//                       (x to the right, y downwards); the viewer names its regions, e.g.
//                       "window", "view", "tf" (the 1D editor's plot), "tf2d"
//   press BUTTON        BUTTON is left, right or middle
//   release BUTTON
//   wheel CLICKS        scroll by CLICKS (may be negative or fractional)
//   panel NAME          show the panel NAME (as `volvis view --panel` names them)
//   wait FRAMES         let FRAMES frames pass without input
//   drop FILE           drop FILE (a path without spaces) on the window: a volume opens,
//                       a .json file loads as a scene
//   key CHORD           press and release a letter key, with modifiers: z, ctrl+z,
//                       ctrl+shift+z
//   save FILE           write the scene as it stands to FILE (a path without spaces), as
//                       --save-scene does at the end; never a file the run read
//
// The viewer plays one event per frame, so that every press and move is seen by a frame
// of its own, as with a real mouse.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace volvis::viewer {

struct InputEvent {
    enum class Kind { Move, Press, Release, Wheel, Panel, Wait, Drop, Key, Save };
    Kind kind = Kind::Wait;
    // The region of a move, the panel of a panel event, a dropped or saved file, a key's
    // letter.
    std::string name;
    float x = 0.f, y = 0.f;
    int button = 0;                    // 0 left, 1 right, 2 middle
    float amount = 0.f;                // wheel clicks, frames to wait
    bool ctrl = false, shift = false;  // a key's modifiers
    bool operator==(const InputEvent&) const = default;
};

// Parses a script; throws Error "<source>:<line>: <problem>".
std::vector<InputEvent> parse_input_script(const std::string& text,
                                           const std::string& source);
std::vector<InputEvent> read_input_script(const std::string& path);

// Hands out a script's events one frame at a time.
class InputPlayer {
  public:
    InputPlayer() = default;
    explicit InputPlayer(std::vector<InputEvent> events) : events_(std::move(events)) {}
    // The event of this frame, if any; a wait gives nothing for its number of frames.
    std::optional<InputEvent> next_frame();
    bool finished() const { return next_ >= events_.size() && waiting_ <= 0; }

  private:
    std::vector<InputEvent> events_;
    std::size_t next_ = 0;
    int waiting_ = 0;
};

}  // namespace volvis::viewer
