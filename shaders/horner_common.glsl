/* Coefficient access shared by the Horner blossom and the gradient. */

float bernstein_coefficient(int block, int index)
{
  return surf.coef[block * COEF_VEC4S + index / 4][index % 4];
}

/* The degree comes from the uniform block: a compile-time bound would let compilers unroll
 * these loops into code larger than the unrolled blossom (llvmpipe does). */
int surface_degree()
{
  return min(int(surf.options.z + 0.5), DEGREE);
}
