#include "volvis/viewer/input_script.h"

#include <gtest/gtest.h>

#include "volvis/util/error.h"

namespace volvis::viewer {
namespace {

using Kind = InputEvent::Kind;

TEST(InputScript, ParsesEveryEvent) {
    std::vector<InputEvent> events = parse_input_script(
        "# drag in the view\n"
        "move view 0.5 0.25\n"
        "press left   # comment\n"
        "\n"
        "release right\n"
        "wheel -1.5\n"
        "panel tf\n"
        "wait 3\n"
        "drop /data/head.nrrd\n"
        "key ctrl+shift+z\n"
        "key y\n"
        "save /tmp/scene.json\n",
        "s.txt");
    ASSERT_EQ(events.size(), 10u);
    EXPECT_EQ(events[0], (InputEvent{Kind::Move, "view", 0.5f, 0.25f, 0, 0.f}));
    EXPECT_EQ(events[1], (InputEvent{Kind::Press, "", 0.f, 0.f, 0, 0.f}));
    EXPECT_EQ(events[2], (InputEvent{Kind::Release, "", 0.f, 0.f, 1, 0.f}));
    EXPECT_EQ(events[3].amount, -1.5f);
    EXPECT_EQ(events[4].name, "tf");
    EXPECT_EQ(events[5], (InputEvent{Kind::Wait, "", 0.f, 0.f, 0, 3.f}));
    EXPECT_EQ(events[6], (InputEvent{Kind::Drop, "/data/head.nrrd", 0.f, 0.f, 0, 0.f}));
    EXPECT_EQ(events[7], (InputEvent{Kind::Key, "z", 0.f, 0.f, 0, 0.f, true, true}));
    EXPECT_EQ(events[8], (InputEvent{Kind::Key, "y", 0.f, 0.f, 0, 0.f, false, false}));
    EXPECT_EQ(events[9], (InputEvent{Kind::Save, "/tmp/scene.json", 0.f, 0.f, 0, 0.f}));
}

TEST(InputScript, ErrorsNameTheLine) {
    auto message = [](const std::string& text) {
        try {
            parse_input_script(text, "s.txt");
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("wait 1\njump 3\n"),
              "s.txt:2: unknown event 'jump' (known: move, press, release, wheel, panel, "
              "wait, drop, key, save)");
    EXPECT_EQ(message("move view 1\n"), "s.txt:1: move: expected REGION X Y");
    EXPECT_EQ(message("press thumb\n"),
              "s.txt:1: unknown button 'thumb' (known: left, right, middle)");
    EXPECT_EQ(message("wait 1.5\n"), "s.txt:1: wait: expected a whole number of FRAMES");
    EXPECT_EQ(message("wheel 1 2\n"), "s.txt:1: wheel: unexpected '2'");
    EXPECT_EQ(message("drop\n"), "s.txt:1: drop: expected FILE");
    EXPECT_EQ(message("save\n"), "s.txt:1: save: expected FILE");
    EXPECT_EQ(message("key alt+z\n"),
              "s.txt:1: unknown modifier 'alt' (known: ctrl, shift)");
    EXPECT_EQ(message("key ctrl+F1\n"),
              "s.txt:1: key: expected a letter a-z after the modifiers in 'ctrl+F1'");
}

TEST(InputScript, PlayerGivesOneEventAFrameAndWaits) {
    InputPlayer player(parse_input_script("press left\nwait 2\nrelease left\n", "s"));
    EXPECT_EQ(player.next_frame()->kind, Kind::Press);
    EXPECT_FALSE(player.next_frame());
    EXPECT_FALSE(player.next_frame());
    EXPECT_FALSE(player.finished());
    EXPECT_EQ(player.next_frame()->kind, Kind::Release);
    EXPECT_TRUE(player.finished());
    EXPECT_FALSE(player.next_frame());
}

}  // namespace
}  // namespace volvis::viewer
