/* Host wrapper for the standalone moderngl renderer: declarations and entry point. */
layout(std140) uniform SurfaceBlock {
  SurfaceData surf;
};

in vec4 v_clip;
layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_distance;
