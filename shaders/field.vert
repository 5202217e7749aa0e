#version 330 core
// A single triangle that covers the viewport, from gl_VertexID alone (a core profile still
// needs a bound, empty VAO). uv runs over [0, 1] across the viewport, (0, 0) at the bottom left.

out vec2 uv;

void main() {
  vec2 p = vec2((gl_VertexID == 1) ? 3.0 : -1.0, (gl_VertexID == 2) ? 3.0 : -1.0);
  uv = 0.5 * (p + 1.0);
  gl_Position = vec4(p, 0.0, 1.0);
}
