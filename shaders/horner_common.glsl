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

/* The blossom's coefficient in the precision of its arithmetic: with ISOLATE_DOUBLE each float
 * of the block is completed by its rounding residual b - float(b), read from coef_low (texel
 * (index / 4, block), uniforms.low_texels), so the sum is the float64 coefficient to 48 bits. */
REAL weighted_coefficient_exact(int block, int index, float multinomial)
{
#if ISOLATE_DOUBLE
  float low = texelFetch(coef_low, ivec2(index / 4, block), 0)[index % 4];
  return REAL(weighted_coefficient(block, index, multinomial)) + REAL(low);
#else
  return weighted_coefficient(block, index, multinomial);
#endif
}

/* The degree comes from the uniform block: a compile-time bound would let compilers unroll
 * these loops into code larger than the unrolled blossom (llvmpipe does). */
int surface_degree()
{
  return min(int(surf.options.z + 0.5), DEGREE);
}
