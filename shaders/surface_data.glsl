/* Per-surface data: one uniform block, so editing coefficients or moving the camera never
 * recompiles. q are normalized object coordinates: the view volume is |q| <= 1 (sphere) or
 * max|q_i| <= 1 (box). */
struct SurfaceData {
  mat4 clip_from_q;   /* view-projection * object matrix * radius */
  mat4 q_from_view;   /* inverse of view matrix * object matrix * radius */
  mat4 projection;    /* the view's projection (OpenGL clip space) */
  mat4 world_from_q;  /* object matrix * radius */
  vec4 eye_q;         /* camera position in q */
  vec4 front_color;   /* rgb, a */
  vec4 back_color;
  vec4 light_key;     /* world direction towards the key light, w: intensity */
  vec4 light_fill;    /* world direction towards the fill light, w: intensity */
  vec4 options;       /* x: box clip (1) or sphere (0), y: output (0 colour, 1 distance), z: degree,
                       * w: curvature shown (0 Gaussian, 1 mean) */
  vec4 domain;        /* x: tetrahedra in use, y: 1 for the fan, w: inner ball radius
                       * (domain_adaptive.glsl) */
  vec4 fan_planes[4]; /* xyz: normals of the fan's planes through its axis (domain_adaptive.glsl) */
  vec4 effect_params; /* x: contour spacing (world), y: |grad f| at which the glow fades (1/e),
                       * z: |Gaussian curvature| (world) shown at full colour,
                       * w: opacity of each layer (transparency) */
  vec4 cap_color;     /* clip_cap colour */
  vec4 contour_axis;  /* xyz: world direction the contours measure along; w: 1 = distance instead */
  vec4 scene_lights;  /* x: how many scene lights light the surface (0: the camera rig),
                       * y: 1 in X-ray (effects/transparency.glsl composites as Blender does there),
                       * z: 1 for SURFER's lighting of a .jsurf file (effects/lighting.glsl) */
  vec4 ambient;       /* world colour, the ambient light of scene lighting */
  vec4 surfer_front;  /* SURFER lighting (scene_lights.z = 1): ambient, diffuse, specular, shininess */
  vec4 surfer_back;
  vec4 selection;     /* rgb: the theme's colour of a selected (or the active) object, w: a pixel's width
                       * in NDC; w = 0: not selected (shaders/selection.glsl) */
  vec4 light_position[MAX_SCENE_LIGHTS];  /* xyz: world position (direction towards a sun), w: 0 sun, 1 point, 2 spot */
  vec4 light_color[MAX_SCENE_LIGHTS];     /* rgb: colour times energy (W, or W/m^2 for a sun), w: spot cos(half angle) */
  vec4 light_direction[MAX_SCENE_LIGHTS]; /* spot direction (world) */
  vec4 frustum_rect;  /* the frustum form's screen rectangle in NDC: x0, y0, x1, y1 (frustum.glsl) */
  vec4 frustum_info;  /* x: depth slabs in use, y: rows of the rectangle, z: its pixel columns,
                       * w: the first of them (frustum.glsl) */
  vec4 frustum_grid;  /* x: the viewport's width in pixels, y: the first strip's texel */
  vec4 frustum_depth[(FRUSTUM_SLABS + 4) / 4]; /* the slabs' bounds in view depth */
  mat4 bary_from_q[TETRAHEDRA]; /* barycentric coordinates on each domain tetrahedron */
  vec4 block_info[TETRAHEDRA];  /* x: 1 if the block's coefficients change sign, y: their sign */
  vec4 coef[COEF_VEC4S * TETRAHEDRA]; /* Bernstein coefficients, one block per tetrahedron */
};
