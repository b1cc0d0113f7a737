#version 450
// Video: which 16 x 16 blocks of the tone map T changed by more than uTolerance at any
// pixel since the line passes last computed them (pipeline/carry_stage.cpp). A changed
// block's reference takes this frame's T, so the reference never drifts more than the
// tolerance from the frame, however slowly the picture changes; uReset: every block
// counts as changed (a cold frame, or a carry refused).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uTone;
layout(r16, binding = 0) uniform image2D uRef;
layout(std430, binding = 0) buffer Changed { uint changed[]; };
uniform float uTolerance;
uniform int uReset;
shared uint groupChanged;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uRef);
  if (gl_LocalInvocationIndex == 0u) groupChanged = uReset != 0 ? 1u : 0u;
  barrier();
  // No early return before the barriers: pixels outside the frame change nothing.
  bool inside = p.x < size.x && p.y < size.y;
  float t = inside ? texelFetch(uTone, p, 0).r : 0.0;
  if (inside && uReset == 0 && abs(t - imageLoad(uRef, p).r) > uTolerance) atomicOr(groupChanged, 1u);
  barrier();
  bool blockChanged = groupChanged != 0u;
  if (inside && blockChanged) imageStore(uRef, p, vec4(t));
  if (gl_LocalInvocationIndex == 0u) changed[gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x] = blockChanged ? 1u : 0u;
}
