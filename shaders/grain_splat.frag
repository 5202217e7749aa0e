#version 330 core
// Area coverage of one pixel by one grain, summed over grains by additive blending into a
// single-channel float target (overlaps in a compacted packing may exceed 1; the display pass
// clamps).

in vec2 offset_px;
flat in float edge_px;
flat in float gain;

layout(location = 0) out float coverage;

void main() {
  float d = length(offset_px);
  float c = gain * clamp(edge_px + 0.5 - d, 0.0, 1.0);
  if (c <= 0.0) discard;
  coverage = c;
}
