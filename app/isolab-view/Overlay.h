#pragma once
/// @file Overlay.h
/// @brief A text overlay for the viewer (fps, triangles, vertices sent, modes): lines of text
/// rasterised on the CPU with a built-in 5 × 7 font into a texture, drawn over the top-left corner.
#include <cstdint>
#include <string>
#include <vector>

namespace isolab::view {

/// Rasterises @p lines (upper-cased; characters outside A–Z, 0–9 and " .:/()-=,%" become blanks) into a
/// width × height single-channel coverage image, @p scale pixels per font pixel, rows top to bottom.
std::vector<std::uint8_t> rasteriseText(const std::vector<std::string>& lines, int scale, int& width, int& height);

class Overlay {
public:
    Overlay() = default;
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;
    /// Compiles the overlay program; false with @p error set on failure.
    bool initialise(std::string& error);
    /// Draws the lines at the top left of a viewport of the given size (pixels).
    void draw(const std::vector<std::string>& lines, int viewportWidth, int viewportHeight);

private:
    unsigned m_program = 0, m_vao = 0, m_texture = 0;
};

}  // namespace isolab::view
