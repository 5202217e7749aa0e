#version 330 core
// Maps a scalar texture through a 256-entry colour table: the pressure field through viridis,
// or a solid fraction (grain coverage or the grid's rho_s) through the grey density scale.
// The field texture is sampled with linear filtering; for a cell-centred grid that is bilinear
// interpolation between cell centres, and for the coverage texture (one texel per pixel) it
// returns the texel itself.

in vec2 uv;

uniform sampler2D field;
uniform sampler2D lut;     // 256 x 1
uniform float scale;       // field value -> [0, 1] colour-table coordinate
uniform bool inlet_row0;   // field row 0 is the inlet (a grid), drawn at the top of the frame

out vec4 colour;

void main() {
  vec2 st = inlet_row0 ? vec2(uv.x, 1.0 - uv.y) : uv;
  float v = clamp(texture(field, st).r * scale, 0.0, 1.0);
  colour = vec4(texture(lut, vec2((0.5 + 255.0 * v) / 256.0, 0.5)).rgb, 1.0);
}
