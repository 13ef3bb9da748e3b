/* The frustum form (addon/core/frustum.py): the surface in tensor Bernstein form over boxes of
 * the view frustum — a screen tile times a depth slab — computed in float64 once per view and
 * each scaled to its own coefficients. A view ray's univariate coefficients in a box are
 *   c_k = sum_ij b_kij B_i(u) B_j(v)                           (frustum.py, eq. 1)
 * with (u, v) the pixel's place in its tile: (d + 1)^3 multiply-adds, no blossom. Boxes of one
 * sign are skipped unread. The texture frustum_coef holds the table of boxes, then the boxes
 * (uniforms.frustum_texels): texel (i (d + 1) + j, box row + m) holds b_kij, k = 4m .. 4m + 3. */

#define FRUSTUM_K4 ((DEGREE + 4) / 4)
#define EMPTY_NEGATIVE -2 /* a table entry: the box's coefficients are all negative (frustum.py) */

/* B_i^d(s) = C(d, i) s^i (1 - s)^(d - i), i = 0 .. d: products of non-negative numbers. The
 * loops here run to the uniform block's degree, not the constant DEGREE, so that the compiler
 * does not unroll them (at degree 16 that took 17 s on llvmpipe, against 1.8 s). */
void bernstein_basis(float s, out float b[DEGREE + 1])
{
  int d = surface_degree();
  float power = 1.0;
  for (int i = 0; i <= d; i++) {
    b[i] = power;
    power *= s;
  }
  power = 1.0;
  float binomial = 1.0;
  for (int i = d; i >= 0; i--) {
    b[i] *= power * binomial;
    power *= 1.0 - s;
    binomial = binomial * float(i) / float(d - i + 1);
  }
}

void frustum_coefficients(int row, float bu[DEGREE + 1], float bv[DEGREE + 1], out float c[DEGREE + 1])
{
  vec4 acc[FRUSTUM_K4];
  for (int m = 0; m < FRUSTUM_K4; m++) {
    acc[m] = vec4(0.0);
  }
  /* One flat loop over (i, j) with a uniform bound: nested loops bounded by the arrays' size
   * are unrolled by the compiler (14 s to compile at degree 12 on llvmpipe, against 2 s). */
  int width = surface_degree() + 1;
  for (int n = 0; n < width * width; n++) {
    int i = n / width;
    float w = bu[i] * bv[n - i * width];
    ivec2 texel = ivec2(i * (DEGREE + 1) + n - i * width, row);
    for (int m = 0; m < FRUSTUM_K4; m++) {
      acc[m] += w * texelFetch(frustum_coef, texel + ivec2(0, m), 0);
    }
  }
  for (int k = 0; k <= DEGREE; k++) {
    c[k] = acc[k / 4][k % 4];
  }
}

/* c (on [0, 1]) restricted to [lo, hi] by two de Casteljau splits. */
void restrict_bernstein(inout float c[DEGREE + 1], float lo, float hi)
{
  float left[DEGREE + 1];
  float right[DEGREE + 1];
  if (hi < 1.0) {
    split_bernstein(c, hi, left, right);
    c = left;
  }
  if (lo > 0.0) {
    split_bernstein(c, lo / hi, left, right);
    c = right;
  }
}

float frustum_depth(int s)
{
  return surf.frustum_depth[s / 4][s % 4];
}

/* Table entry n: the box's index, or -1 / -2 where its coefficients are all positive / negative. */
int frustum_entry(int n)
{
  int texel = n / 4;
  int width = (DEGREE + 1) * (DEGREE + 1);
  return int(texelFetch(frustum_coef, ivec2(texel % width, texel / width), 0)[n % 4]);
}

/* What a view ray needs of the form: its tile, and the Bernstein bases at its place in it. */
struct FrustumPixel {
  ivec2 tile;
  int tiles;
  float bu[DEGREE + 1];
  float bv[DEGREE + 1];
};

FrustumPixel frustum_pixel(Ray ray)
{
  FrustumPixel px;
  vec4 rect = surf.frustum_rect;
  px.tiles = int(surf.frustum_info.y + 0.5);
  vec2 uv = clamp((ray.ndc - rect.xy) / (rect.zw - rect.xy), 0.0, 1.0) * float(px.tiles);
  px.tile = min(ivec2(uv), ivec2(px.tiles - 1));
  uv -= vec2(px.tile);
  bernstein_basis(uv.x, px.bu);
  bernstein_basis(uv.y, px.bv);
  return px;
}

int frustum_slabs()
{
  return min(int(surf.frustum_info.x + 0.5), FRUSTUM_SLABS);
}

/* Piece s of a view ray is its part [a, b] (ray units) in slab s, clipped to [t0, t1], and
 * [lo, hi] that part in the slab's tau: false when it is empty. */
bool frustum_span(Ray ray, int s, float t0, float t1, out float a, out float b, out float lo, out float hi)
{
  float near = frustum_depth(s);
  float far = frustum_depth(s + 1);
  /* Clipped in depth units, so that a slab's own bounds give tau exactly 0 and 1: computed
   * from ray units, rounding cut slivers off both slabs at a boundary, and a root there was
   * missed by both (lines of wrong pixels where the surface crosses a slab's plane). */
  float lo_depth = max(near, t0 / ray.depth_scale);
  float hi_depth = min(far, t1 / ray.depth_scale);
  a = lo_depth == near ? near * ray.depth_scale : t0;
  b = hi_depth == far ? far * ray.depth_scale : t1;
  lo = (lo_depth - near) / (far - near);
  hi = (hi_depth - near) / (far - near);
  return b > a;
}

/* The box of slab s that the pixel's ray crosses: its index, or -1 / -2 (one sign: no root). */
int frustum_box(FrustumPixel px, int s)
{
  return frustum_entry((s * px.tiles + px.tile.y) * px.tiles + px.tile.x);
}

/* The ray's univariate Bernstein coefficients c on [lo, hi] of a stored box's tau. */
void frustum_box_coefficients(FrustumPixel px, int box, float lo, float hi, out float c[DEGREE + 1])
{
  int first_box_row = int(surf.frustum_info.z + 0.5);
  frustum_coefficients(first_box_row + box * FRUSTUM_K4, px.bu, px.bv, c);
  restrict_bernstein(c, lo, hi);
}
