#pragma once
// GLSL 3.30 core sources of the renderer's programs (internal to vdt_render).

namespace vdt::render::internal {

/// Lit solids and the table: Blinn-Phong, key light shadow map with PCF.
/// Compile-time variants, #defined after the #version line: VDT_TABLE (the
/// table's program: normal +-z, the grid) and VDT_SOFT_SHADOWS (4 PCF taps).
extern const char* const kLitVertexShader;
extern const char* const kLitFragmentShader;
/// Depth-only pass from the key light.
extern const char* const kShadowVertexShader;
extern const char* const kShadowFragmentShader;
/// Silhouette outline of highlighted solids (back faces pushed out on screen).
extern const char* const kOutlineVertexShader;
extern const char* const kOutlineFragmentShader;
/// Screen-space wide lines: one quad per segment.
extern const char* const kLineVertexShader;
extern const char* const kLineFragmentShader;

}  // namespace vdt::render::internal
