/* The frustum form (addon/core/frustum.py): the surface in Bernstein form over strips of the
 * view frustum — one pixel column, a row of the screen rectangle, a depth slab — computed in
 * float64 once per view and each scaled to its own coefficients. A view ray's univariate
 * coefficients in its strip are
 *   c_k = sum_j a_kj B_j(v)                                    (frustum.py, eq. 2)
 * with v the pixel's place in its row: (d + 1)^2 multiply-adds (the sum over the column's u
 * was done on the CPU), no blossom. Strips of one sign are skipped unread. The texture
 * frustum_coef is read as one line of texels, FRUSTUM_TEXTURE_WIDTH a row
 * (uniforms.frustum_texels): the strips' table, then the strips, texel
 * base + (strip (d + 1) + j) K4 + m holding a_kj, k = 4m .. 4m + 3. */

#define FRUSTUM_K4 ((DEGREE + 4) / 4)
#define EMPTY_NEGATIVE -2 /* a table entry: the strip's coefficients are all negative (frustum.py) */

/* B_i^d(s) = C(d, i) s^i (1 - s)^(d - i), i = 0 .. d: products of non-negative numbers. The
 * loops here and in frustum_strip_coefficients run to the constant DEGREE, so that the compiler
 * unrolls them and every array index is a constant: llvmpipe reads and writes an array at an
 * index known only at run time lane by lane. Flat loops unroll to O(d) and O(d^2) lines
 * (compile times: bench/compile_time.md). */
void bernstein_basis(float s, out float b[DEGREE + 1])
{
  const int d = DEGREE;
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

vec4 frustum_texel(int n)
{
  return texelFetch(frustum_coef, ivec2(n % FRUSTUM_TEXTURE_WIDTH, n / FRUSTUM_TEXTURE_WIDTH), 0);
}

float frustum_depth(int s)
{
  return surf.frustum_depth[s / 4][s % 4];
}

/* Table entry n: the strip's index, or -1 / -2 where its coefficients are all positive / negative. */
int frustum_entry(int n)
{
  return int(frustum_texel(n / 4)[n % 4]);
}

/* What a view ray needs of the form: its column and row, and the Bernstein basis at its
 * place v in the row; centred: the ray passes through its pixel column's centre, whose u the
 * strips hold (rays off the centres, and columns outside the rectangle, read the volume's form). */
struct FrustumPixel {
  bool centred;
  int column;
  int row;
  float bv[DEGREE + 1];
};

FrustumPixel frustum_pixel(Ray ray)
{
  FrustumPixel px;
  vec4 rect = surf.frustum_rect;
  float x = ((ray.ndc.x + 1.0) * surf.frustum_grid.x - 1.0) * 0.5; /* the pixel column, from 0 */
  float column = floor(x + 0.5);
  px.column = int(column) - int(surf.frustum_info.w + 0.5);
  px.centred = abs(x - column) < 0.01 && px.column >= 0 && px.column < int(surf.frustum_info.z + 0.5);
  int rows = int(surf.frustum_info.y + 0.5);
  float v = clamp((ray.ndc.y - rect.y) / (rect.w - rect.y), 0.0, 1.0) * float(rows);
  px.row = min(int(v), rows - 1);
  bernstein_basis(v - float(px.row), px.bv);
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

/* The strip of slab s that the pixel's ray crosses: its index, or -1 / -2 (one sign: no root). */
int frustum_strip(FrustumPixel px, int s)
{
  int rows = int(surf.frustum_info.y + 0.5);
  int columns = int(surf.frustum_info.z + 0.5);
  return frustum_entry((s * columns + px.column) * rows + px.row);
}

/* The ray's univariate Bernstein coefficients c on [lo, hi] of a stored strip's tau (eq. 2):
 * (d + 1) K4 texel reads, unrolled (bernstein_basis). */
void frustum_strip_coefficients(FrustumPixel px, int strip, float lo, float hi, out float c[DEGREE + 1])
{
  vec4 acc[FRUSTUM_K4];
  for (int m = 0; m < FRUSTUM_K4; m++) {
    acc[m] = vec4(0.0);
  }
  int first = int(surf.frustum_grid.y + 0.5) + strip * (DEGREE + 1) * FRUSTUM_K4;
  for (int j = 0; j <= DEGREE; j++) {
    float w = px.bv[j];
    for (int m = 0; m < FRUSTUM_K4; m++) {
      acc[m] += w * frustum_texel(first + j * FRUSTUM_K4 + m);
    }
  }
  for (int k = 0; k <= DEGREE; k++) {
    c[k] = acc[k / 4][k % 4];
  }
  interval_coefficients(c, lo, hi, c);
}
