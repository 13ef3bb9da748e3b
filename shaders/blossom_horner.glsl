/* The ray's univariate Bernstein coefficients by Horner's rule on binary forms.
 *
 * With L_n(s, t) = s alpha_n + t gamma_n, the homogeneous form of the surface,
 *   F(beta) = sum_a b_a d!/(a1! a2! a3! a4!) beta^a            (seed eq. 1),
 * gives F(s alpha + t gamma) = sum_k C(d, k) c_k s^(d-k) t^k, where c_k = B(f)(alpha^(d-k),
 * gamma^k) are exactly the coefficients of Lemma 1. Nested Horner in beta_1, beta_2, beta_3
 * (powers of L_4 kept incrementally) multiplies only by linear forms with non-negative
 * coefficients, so it is as stable as de Casteljau; it needs four arrays of DEGREE + 1 floats
 * instead of C(d+3, 3), and about d^4/2 multiply-adds instead of the blossom's ~d^5/15.
 *
 * A binary form is stored as f[k] = coefficient of s^(p-k) t^k for its
 * degree p, with zeros above p, so every operation runs over the full constant width (the
 * compiler keeps the arrays in registers) while the loops over the coefficients stay dynamic. */

/* f times (a s + g t); the zero entries above f's degree make this exact. */
void form_times_linear(inout REAL f[DEGREE + 1], REAL a, REAL g)
{
  for (int k = DEGREE; k > 0; k--) {
    f[k] = f[k] * a + f[k - 1] * g;
  }
  f[0] *= a;
}

void form_set_constant(out REAL f[DEGREE + 1], REAL value)
{
  for (int k = 1; k <= DEGREE; k++) {
    f[k] = 0.0;
  }
  f[0] = value;
}

void form_add_scaled(inout REAL f[DEGREE + 1], REAL weight, REAL g[DEGREE + 1])
{
  for (int k = 0; k <= DEGREE; k++) {
    f[k] += weight * g[k];
  }
}

void ray_coefficients(int block, vec4 alpha, vec4 gamma, out REAL c[DEGREE + 1])
{
  int d = surface_degree();
  int total = (d + 1) * (d + 2) * (d + 3) / 6;
  REAL outer[DEGREE + 1];
  REAL mid[DEGREE + 1];
  REAL inner[DEGREE + 1];
  REAL power4[DEGREE + 1];
  float choose1 = 1.0; /* C(d, a1) */
  for (int a1 = d; a1 >= 0; a1--) {
    int n1 = d - a1;
    int plane = total - (n1 + 1) * (n1 + 2) * (n1 + 3) / 6;
    float choose2 = 1.0; /* C(n1, a2) */
    for (int a2 = n1; a2 >= 0; a2--) {
      int n2 = n1 - a2;
      int row = plane + (n1 + 1) * (n1 + 2) / 2 - (n2 + 1) * (n2 + 2) / 2;
      /* inner = sum_a3 b_a multinomial(a) L3^a3 L4^(n2-a3), Horner over a3 */
      float choose3 = 1.0; /* C(n2, a3) */
      form_set_constant(inner, weighted_coefficient_exact(block, row + n2, choose1 * choose2));
      form_set_constant(power4, 1.0);
      for (int a3 = n2 - 1; a3 >= 0; a3--) {
        form_times_linear(inner, alpha.z, gamma.z);
        form_times_linear(power4, alpha.w, gamma.w);
        choose3 = choose3 * float(a3 + 1) / float(n2 - a3);
        form_add_scaled(inner, weighted_coefficient_exact(block, row + a3, choose1 * choose2 * choose3), power4);
      }
      /* mid = mid * L2 + inner */
      if (a2 == n1) {
        mid = inner;
      }
      else {
        form_times_linear(mid, alpha.y, gamma.y);
        form_add_scaled(mid, 1.0, inner);
      }
      choose2 = choose2 * float(a2) / float(n1 - a2 + 1);
    }
    /* outer = outer * L1 + mid */
    if (a1 == d) {
      outer = mid;
    }
    else {
      form_times_linear(outer, alpha.x, gamma.x);
      form_add_scaled(outer, 1.0, mid);
    }
    choose1 = choose1 * float(a1) / float(d - a1 + 1);
  }
  REAL binomial = 1.0; /* C(d, k), exact in the type of c */
  for (int k = 0; k <= DEGREE; k++) {
    c[k] = outer[k] / binomial;
    binomial = binomial * REAL(d - k) / REAL(k + 1);
  }
}
