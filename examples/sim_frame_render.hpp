/// @file sim_frame_render.hpp
/// One offscreen frame of a MuJoCo scene written as a PNG, for nao_kick_sim --png: a headless OpenGL context through
/// EGL (Mesa's software renderer works without a display), MuJoCo's renderer, and a minimal PNG writer (stored,
/// i.e. uncompressed, deflate blocks; CRC-32 and Adler-32 as the PNG and zlib specifications define them).
#pragma once

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace kickdyn_examples {

namespace png_detail {

inline std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0xFFFFFFFFU) {
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) {
      crc = (crc >> 1) ^ (0xEDB88320U & (0U - (crc & 1U)));
    }
  }
  return crc;
}

inline void put32(std::vector<std::uint8_t>& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) {
    out.push_back(static_cast<std::uint8_t>(value >> shift));
  }
}

inline void chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& body) {
  put32(out, static_cast<std::uint32_t>(body.size()));
  std::vector<std::uint8_t> typed(type, type + 4);
  typed.insert(typed.end(), body.begin(), body.end());
  out.insert(out.end(), typed.begin(), typed.end());
  put32(out, crc32(typed.data(), typed.size()) ^ 0xFFFFFFFFU);
}

}  // namespace png_detail

/// Writes an 8-bit RGB image (rows top to bottom) as a PNG file; false if the file cannot be written.
inline bool writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  using namespace png_detail;
  std::vector<std::uint8_t> raw;  // each row: filter byte 0, then the pixels
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    raw.insert(raw.end(), rgb.begin() + static_cast<long>(row * static_cast<std::size_t>(y)),
               rgb.begin() + static_cast<long>(row * static_cast<std::size_t>(y + 1)));
  }
  std::vector<std::uint8_t> zlib = {0x78, 0x01};
  std::uint32_t a = 1;
  std::uint32_t b = 0;
  for (std::size_t offset = 0; offset < raw.size(); offset += 65535) {
    const std::size_t size = std::min<std::size_t>(65535, raw.size() - offset);
    zlib.push_back(offset + size == raw.size() ? 1 : 0);
    zlib.push_back(static_cast<std::uint8_t>(size & 0xFF));
    zlib.push_back(static_cast<std::uint8_t>(size >> 8));
    zlib.push_back(static_cast<std::uint8_t>(~size & 0xFF));
    zlib.push_back(static_cast<std::uint8_t>((~size >> 8) & 0xFF));
    for (std::size_t i = offset; i < offset + size; ++i) {
      zlib.push_back(raw[i]);
      a = (a + raw[i]) % 65521U;
      b = (b + a) % 65521U;
    }
  }
  put32(zlib, (b << 16) | a);
  std::vector<std::uint8_t> header;
  put32(header, static_cast<std::uint32_t>(width));
  put32(header, static_cast<std::uint32_t>(height));
  header.insert(header.end(), {8, 2, 0, 0, 0});  // 8 bits, RGB, deflate, no filter, no interlace
  std::vector<std::uint8_t> file = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  chunk(file, "IHDR", header);
  chunk(file, "IDAT", zlib);
  chunk(file, "IEND", {});
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(file.data()), static_cast<std::streamsize>(file.size()));
  return static_cast<bool>(out);
}

/// Renders the current state of (model, data) from a camera looking at `target` and writes it to `path`. Returns
/// an empty string on success, else why not (no EGL display, no context, the file).
inline std::string renderFrame(const mjModel* model, mjData* data, const std::array<double, 3>& target,
                               const std::string& path) {
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  EGLDisplay display = get_platform_display != nullptr
                           ? get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr)
                           : eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0;
  EGLint minor = 0;
  if (display == EGL_NO_DISPLAY || eglInitialize(display, &major, &minor) != EGL_TRUE) {
    return "no EGL display";
  }
  const EGLint attributes[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24,
                               EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, attributes, &config, 1, &count) != EGL_TRUE || count < 1 ||
      eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    eglTerminate(display);
    return "no EGL configuration for desktop OpenGL";
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT || eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
    eglTerminate(display);
    return "no surfaceless OpenGL context";
  }
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext render;
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjr_defaultContext(&render);
  mjv_makeScene(model, &scene, 2000);
  mjr_makeContext(model, &render, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &render);
  const int width = render.offWidth;
  const int height = render.offHeight;
  camera.lookat[0] = target[0];
  camera.lookat[1] = target[1];
  camera.lookat[2] = target[2];
  camera.distance = 0.9;
  camera.azimuth = 150.0;
  camera.elevation = -20.0;
  mjv_updateScene(model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
  const mjrRect viewport = {0, 0, width, height};
  mjr_render(viewport, &scene, &render);
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  mjr_readPixels(pixels.data(), nullptr, viewport, &render);
  mjr_freeContext(&render);
  mjv_freeScene(&scene);
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display, context);
  eglTerminate(display);
  std::vector<std::uint8_t> flipped(pixels.size());  // OpenGL's rows run bottom to top
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    std::copy_n(pixels.begin() + static_cast<long>(row * static_cast<std::size_t>(height - 1 - y)), row,
                flipped.begin() + static_cast<long>(row * static_cast<std::size_t>(y)));
  }
  return writePng(path, width, height, flipped) ? "" : "cannot write " + path;
}

}  // namespace kickdyn_examples
