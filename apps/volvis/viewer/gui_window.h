// GuiWindow: a GLFW window with an OpenGL 3.3 core context and Dear ImGui on it.
#pragma once

#include <string>
#include <vector>

#include "volvis/io/png.h"

struct GLFWwindow;

namespace volvis::viewer {

class GuiWindow {
  public:
    // Throws Error with a one-line message, suggesting `volvis render`, when no window can
    // be opened (no display).
    GuiWindow(int width, int height, const std::string& title);
    ~GuiWindow();
    GuiWindow(const GuiWindow&) = delete;
    GuiWindow& operator=(const GuiWindow&) = delete;

    bool should_close() const;
    // Processes pending events; waits up to `timeout_seconds` for one first (0: no wait).
    void process_events(double timeout_seconds);
    // Wakes process_events from another thread.
    static void wake();

    // Starts an ImGui frame; the caller may then change ImGui's input state.
    void begin_frame();
    // Draws the ImGui frame into the back buffer; read_pixels() may read it before
    // present() shows it.
    void render_frame();
    void present();
    io::Rgba8Image read_pixels() const;

    // Files dropped on the window since the last call.
    std::vector<std::string> take_dropped_files();

  private:
    static void on_drop(GLFWwindow* window, int count, const char** paths);

    GLFWwindow* window_ = nullptr;
    std::vector<std::string> dropped_;
};

}  // namespace volvis::viewer
