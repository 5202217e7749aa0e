#version 330 core
// Density from the grains: each pixel sums, over the grains near it, the fraction of the pixel
// each grain covers, and maps the sum through the grey scale (0 white, full cover black).
//
// The grains come sorted into square bins as wide as the largest grain's reach, so a pixel
// needs only its own bin and the eight around it; in each bin row those three bins are
// consecutive in the sorted list, and `spans` holds that run's [first, last) per bin. One
// full-viewport triangle thus does the work of 200,000 instanced quads without llvmpipe's
// per-primitive cost (about 1 us each), and the fragment work spreads over its threads.
//
// Coverage profile: a linear rim one pixel wide around radius r integrates to pi (r^2 + 1/12),
// so the rim sits at r_e = sqrt(r^2 - 1/12) and a grain's total is its true area; grains below
// sqrt(1/3) px radius get a 1 px cone of the same area instead (gain = 3 r^2). r_e and the gain
// are computed on the CPU. Then a fine packing keeps its density at any frame size.

uniform sampler2D grains;  // RGBA32F, 2048 wide: x, y (px, window coords), r_e (px), gain
uniform isampler2D spans;  // RG32I, one texel per bin: grains [first, last) of the bin and its
                           // left and right neighbours
uniform ivec2 bins;        // bins across and up
uniform float bin_px;      // bin side (px), the largest grain reach r_e + 0.5
uniform sampler2D lut;     // 256 x 1 grey scale

out vec4 colour;

void main() {
  vec2 p = gl_FragCoord.xy;
  ivec2 b = clamp(ivec2(p / bin_px), ivec2(0), bins - 1);
  float c = 0.0;
  for (int by = max(b.y - 1, 0); by <= min(b.y + 1, bins.y - 1); ++by) {
    ivec2 span = texelFetch(spans, ivec2(b.x, by), 0).rg;
    for (int i = span.x; i < span.y; ++i) {
      vec4 g = texelFetch(grains, ivec2(i & 2047, i >> 11), 0);
      c += g.w * clamp(g.z + 0.5 - distance(p, g.xy), 0.0, 1.0);
    }
  }
  float v = clamp(c, 0.0, 1.0);
  colour = vec4(texture(lut, vec2((0.5 + 255.0 * v) / 256.0, 0.5)).rgb, 1.0);
}
