#version 330 core
// One instance per grain: a screen-aligned quad around the disk, drawn from gl_VertexID alone
// (a 4-vertex triangle strip), so the only buffer is the per-instance (x, y, radius).
//
// The fragment shader gives each pixel the fraction of it the disk covers, with a one-pixel
// linear rim. A linear rim of half-width 0.5 px around radius r integrates to pi (r^2 + 1/12),
// so the rim is drawn at r_e = sqrt(r^2 - 1/12) and the splat's total is the disk's true area.
// Grains below about 0.58 px radius get a fixed 1 px cone scaled to the same area instead:
// then the density of a fine packing stays right at any frame size, which is what the colour
// scale (solid fraction) promises.

layout(location = 0) in vec3 grain;  // x, y, radius (m); y = 0 is the inlet

uniform vec2 cell_m;       // cell width W and length L (m)
uniform vec2 viewport_px;  // plot area (px)

out vec2 offset_px;       // this corner's offset from the disk centre (px)
flat out float edge_px;   // r_e, where the rim's coverage is one half
flat out float gain;      // 1, or the cone's scale for sub-pixel grains

void main() {
  vec2 corner = vec2((gl_VertexID & 1) == 0 ? -1.0 : 1.0, (gl_VertexID & 2) == 0 ? -1.0 : 1.0);
  vec2 px_per_m = viewport_px / cell_m;
  // The plot keeps the cell's aspect ratio to within a pixel, so one scale serves both axes.
  float r = grain.z * 0.5 * (px_per_m.x + px_per_m.y);
  const float r_min = 0.57735027;  // sqrt(1/3): r_e = 0.5 there, where both branches meet
  if (r >= r_min) {
    edge_px = sqrt(r * r - 1.0 / 12.0);
    gain = 1.0;
  } else {
    edge_px = 0.5;
    gain = 3.0 * r * r;
  }
  float half_px = edge_px + 1.0;  // the rim reaches r_e + 0.5; half a pixel more of margin
  offset_px = corner * half_px;
  // Inlet at the top of the frame: y = 0 maps to NDC +1.
  vec2 centre_ndc = vec2(-1.0 + 2.0 * grain.x / cell_m.x, 1.0 - 2.0 * grain.y / cell_m.y);
  gl_Position = vec4(centre_ndc + offset_px * 2.0 / viewport_px, 0.0, 1.0);
}
