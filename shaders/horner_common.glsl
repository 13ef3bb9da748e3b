/* Coefficient access shared by the Horner blossom and the gradient. */

float bernstein_coefficient(int block, int index)
{
  return surf.coef[block * COEF_VEC4S + index / 4][index % 4];
}

/* b_a d!/(a1! a2! a3! a4!), the Horner loops' coefficient: packed so when the generator says
 * WEIGHTED_COEFFICIENTS (the loops' own multinomial updates are then dead code), else
 * weighted here. */
float weighted_coefficient(int block, int index, float multinomial)
{
#if WEIGHTED_COEFFICIENTS
  return bernstein_coefficient(block, index);
#else
  return bernstein_coefficient(block, index) * multinomial;
#endif
}

/* The degree comes from the uniform block: a compile-time bound would let compilers unroll
 * these loops into code larger than the unrolled blossom (llvmpipe does). */
int surface_degree()
{
  return min(int(surf.options.z + 0.5), DEGREE);
}
