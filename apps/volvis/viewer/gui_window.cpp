#include "gui_window.h"

#define GLFW_INCLUDE_NONE
#include <GL/gl.h>
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cstdlib>

#include "volvis/util/error.h"

namespace volvis::viewer {

namespace {

std::string& last_glfw_error() {
    static std::string message;
    return message;
}

Error no_window(const std::string& why) {
    return Error("view",
                 str_cat("cannot open a window (", why,
                         "); use `volvis render` to render to a PNG without a display"));
}

}  // namespace

GuiWindow::GuiWindow(int width, int height, const std::string& title) {
    glfwSetErrorCallback([](int, const char* message) { last_glfw_error() = message; });
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland)) throw no_window("no display");
    if (!glfwInit()) throw no_window(last_glfw_error());
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
        std::string why = last_glfw_error();
        glfwTerminate();
        throw no_window(why);
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    glfwSetWindowUserPointer(window_, this);
    glfwSetDropCallback(window_, on_drop);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; keep no state files
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
}

GuiWindow::~GuiWindow() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window_);
    glfwTerminate();
}

bool GuiWindow::should_close() const { return glfwWindowShouldClose(window_); }

void GuiWindow::process_events(double timeout_seconds) {
    if (timeout_seconds > 0.0)
        glfwWaitEventsTimeout(timeout_seconds);
    else
        glfwPollEvents();
}

void GuiWindow::wake() { glfwPostEmptyEvent(); }

void GuiWindow::begin_frame() {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
}

void GuiWindow::render_frame() {
    ImGui::Render();
    int width = 0, height = 0;
    glfwGetFramebufferSize(window_, &width, &height);
    glViewport(0, 0, width, height);
    glClearColor(0.08f, 0.08f, 0.1f, 1.f);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void GuiWindow::present() { glfwSwapBuffers(window_); }

io::Rgba8Image GuiWindow::read_pixels() const {
    io::Rgba8Image image;
    glfwGetFramebufferSize(window_, &image.width, &image.height);
    std::vector<std::uint8_t> rows(std::size_t(image.width) * image.height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    // OpenGL's rows run bottom to top, PNG's top to bottom.
    std::size_t stride = std::size_t(image.width) * 4;
    image.pixels.resize(rows.size());
    for (int y = 0; y < image.height; ++y)
        std::copy_n(rows.begin() + std::ptrdiff_t(stride * (image.height - 1 - y)),
                    stride, image.pixels.begin() + std::ptrdiff_t(stride * y));
    for (std::size_t i = 3; i < image.pixels.size(); i += 4) image.pixels[i] = 255;
    return image;
}

std::vector<std::string> GuiWindow::take_dropped_files() {
    std::vector<std::string> files;
    files.swap(dropped_);
    return files;
}

void GuiWindow::on_drop(GLFWwindow* window, int count, const char** paths) {
    auto* self = static_cast<GuiWindow*>(glfwGetWindowUserPointer(window));
    for (int i = 0; i < count; ++i) self->dropped_.emplace_back(paths[i]);
}

}  // namespace volvis::viewer
