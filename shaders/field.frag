#version 330 core
// Maps a cell-centred scalar field through a 256-entry colour table: the pressure through
// viridis, or the grid's solid fraction through the grey density scale. Linear filtering of
// the field texture is bilinear interpolation between cell centres (constant in the outer half
// cells). Field row 0 is the inlet, drawn at the top of the frame.

in vec2 uv;

uniform sampler2D field;
uniform sampler2D lut;  // 256 x 1
uniform float scale;    // field value -> [0, 1] colour-table coordinate

out vec4 colour;

void main() {
  float v = clamp(texture(field, vec2(uv.x, 1.0 - uv.y)).r * scale, 0.0, 1.0);
  colour = vec4(texture(lut, vec2((0.5 + 255.0 * v) / 256.0, 0.5)).rgb, 1.0);
}
