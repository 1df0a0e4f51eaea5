/* LIBRA statics (see libra_statics.h for the model and sign conventions).
 *
 * Force parametrisation: with grasping legs G_0..G_{k-1} and L = G_{k-1},
 * f_L = W - sum_{i != L} f_i (W = (0, total weight)) satisfies the force
 * balance; the moment balance about the centre of mass c becomes one linear
 * equation e . u = r on u = (f_i, i != L), with e = ((p_i - p_L) rotated)
 * and r = -(p_L - c)_x W. Its solutions are u = u0 + N z, u0 = r e / |e|^2
 * and N an orthonormal basis of e's complement (a Householder reflection):
 * z has 1 entry for two legs, 3 for three. Every grasping joint's torque is
 * then affine in z, and the best z minimises the largest |affine| / limit.
 */
#include "libra_statics.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#define MAXU 4  /* entries of u: 2 (k - 1), k <= 3 */
#define MAXZ 3  /* entries of z: 2k - 3 */
#define MAXJ 6  /* grasping joints: 2k */

/* Forward kinematics of every leg plus the links' centres and weights. */
typedef struct geom {
    libra_leg_points pt[LIBRA_N_LEGS];
    double mid[LIBRA_N_LEGS][LIBRA_N_JOINTS][2]; /* link centres of mass */
    double grav[LIBRA_N_LEGS][LIBRA_N_JOINTS];   /* torque from link weights */
    double com[2];
} geom;

/* The rest of geometry() once g->pt holds the legs' forward kinematics. */
static void geometry_of_points(const libra_model *m, const libra_stance *s, geom *g)
{
    const double w1 = m->link_mass[0] * m->gravity, w2 = m->link_mass[1] * m->gravity;
    double mx = m->body_mass * s->body.x, my = m->body_mass * s->body.y;
    for (int i = 0; i < LIBRA_N_LEGS; i++) {
        libra_leg_points *p = &g->pt[i];
        double (*c)[2] = g->mid[i];
        for (int a = 0; a < 2; a++) {
            c[0][a] = p->hip[a] + m->link_com[0] * (p->knee[a] - p->hip[a]);
            c[1][a] = p->knee[a] + m->link_com[1] * (p->foot[a] - p->knee[a]);
        }
        /* -(r - c) x (0, -m g) = m g (r_x - c_x) */
        g->grav[i][LIBRA_HIP] = w1 * (c[0][0] - p->hip[0]) + w2 * (c[1][0] - p->hip[0]);
        g->grav[i][LIBRA_KNEE] = w2 * (c[1][0] - p->knee[0]);
        mx += m->link_mass[0] * c[0][0] + m->link_mass[1] * c[1][0];
        my += m->link_mass[0] * c[0][1] + m->link_mass[1] * c[1][1];
    }
    g->com[0] = mx / m->total_mass;
    g->com[1] = my / m->total_mass;
}

static void geometry(const libra_model *m, const libra_stance *s, geom *g)
{
    libra_fk_legs(m, &s->body, s->q, g->pt);
    geometry_of_points(m, s, g);
}

/* The lever of joint j of leg i: foot minus joint point. The contact part
 * of the torque is -(lever x f) = lever_y f_x - lever_x f_y. */
static void lever(const geom *g, int i, int j, double out[2])
{
    const libra_leg_points *p = &g->pt[i];
    const double *c = j == LIBRA_HIP ? p->hip : p->knee;
    out[0] = p->foot[0] - c[0];
    out[1] = p->foot[1] - c[1];
}

static double contact_torque(const double lv[2], const double f[2])
{
    return lv[1] * f[0] - lv[0] * f[1];
}

/* force: 2 entries per leg, flattened (the leg's force at 2 i). */
static void torques_at(const geom *g, const double *force, double torque[][LIBRA_N_JOINTS])
{
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        for (int j = 0; j < LIBRA_N_JOINTS; j++) {
            double lv[2];
            lever(g, i, j, lv);
            torque[i][j] = g->grav[i][j] + contact_torque(lv, &force[2 * i]);
        }
}

void libra_statics_torques(const libra_model *m, const libra_stance *s, const double *force,
                           double torque[LIBRA_N_LEGS][LIBRA_N_JOINTS])
{
    geom g;
    geometry(m, s, &g);
    torques_at(&g, force, torque);
}

void libra_statics_com(const libra_model *m, const libra_stance *s, double com[2])
{
    geom g;
    geometry(m, s, &g);
    com[0] = g.com[0];
    com[1] = g.com[1];
}

double libra_statics_power(const libra_model *m, const double *torque)
{
    double p = 0;
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        for (int j = 0; j < LIBRA_N_JOINTS; j++) {
            const libra_actuator *a = &m->actuator[j];
            double current = torque[LIBRA_N_JOINTS * i + j] / (a->gear_ratio * a->torque_constant);
            p += current * current * a->resistance;
        }
    return p;
}

/* ---- one parameter: min_s max_j |a_j s + b_j| ---------------------------------- */

/* The objective is convex and piecewise linear; when some a_j != 0 its
 * minimum is at a kink, which is where two of the 2n lines +-(a_j s + b_j)
 * cross: a zero of one line, or |line j| = |line k|. Trying every such s
 * (and s = 0, for the all-flat case) finds the minimum exactly. Ties go to
 * the smaller |s| (less internal squeeze between the feet). */
static double eval_1d(int n, const double *a, const double *b, double s)
{
    double g = 0;
    for (int j = 0; j < n; j++) {
        double v = fabs(a[j] * s + b[j]);
        g = v > g ? v : g;
    }
    return g;
}

static double minmax_1d(int n, const double *a, const double *b, double *s_out)
{
    double cand[MAXJ + MAXJ * (MAXJ - 1)];
    int nc = 0;
    for (int j = 0; j < n; j++) {
        if (a[j] != 0)
            cand[nc++] = -b[j] / a[j];
        for (int k = j + 1; k < n; k++) {
            double dm = a[j] - a[k], dp = a[j] + a[k];
            if (dm != 0)
                cand[nc++] = (b[k] - b[j]) / dm;
            if (dp != 0)
                cand[nc++] = -(b[k] + b[j]) / dp;
        }
    }
    double best_s = 0, best = eval_1d(n, a, b, 0);
    for (int c = 0; c < nc; c++) {
        double s = cand[c];
        if (!isfinite(s))
            continue;
        double g = eval_1d(n, a, b, s);
        double tol = 1e-14 * (1.0 + best);
        if (g < best - tol || (g <= best + tol && fabs(s) < fabs(best_s))) {
            best = g < best ? g : best;
            best_s = s;
        }
    }
    *s_out = best_s;
    return best;
}

/* ---- three parameters: min_z max_j |d_j + C_j . z|, an LP ----------------------- */

/* The primal, over x = (z, t):  min t  s.t.  t >= +(d_j + C_j z) and
 * t >= -(d_j + C_j z). Its dual is in standard form with an obvious
 * right-hand side:  max sum_j d_j (u_j - v_j)  s.t.  sum_j C_j (v_j - u_j)
 * = 0,  sum_j (u_j + v_j) = 1,  u, v >= 0  -- nz + 1 rows, 2 nj columns.
 * Solved by a two-phase tableau simplex (artificial basis), Dantzig's rule
 * with a switch to Bland's rule against cycling. The primal optimum is the
 * dual's simplex multipliers, which the tableau holds as the reduced costs
 * of the artificial columns. */

#define LP_ROWS (MAXZ + 1)
#define LP_COLS (2 * MAXJ + LP_ROWS + 1) /* structural, artificial, rhs */
#define LP_EPS 1e-12                     /* reduced costs, on O(1) data */
#define LP_PIV 1e-11                     /* smallest usable pivot */
#define LP_BLAND_AFTER 30
#define LP_MAX_ITER 300

typedef struct lp {
    int m, n, rhs;                  /* rows, structural columns, rhs column */
    double t[LP_ROWS + 2][LP_COLS]; /* rows 0..m-1, m: phase II cost, m+1: phase I */
    int basis[LP_ROWS];
    int iter;
} lp;

/* Two doubles at a time (GCC's vector extension: SSE2 on x86-64). Each
 * lane is the same IEEE multiply and subtract as the scalar loop, so the
 * tableau's bits do not change; only the instruction count does. */
typedef double lp_v2 __attribute__((vector_size(2 * sizeof(double))));

static inline lp_v2 lp_load(const double *a)
{
    lp_v2 v;
    memcpy(&v, a, sizeof v);
    return v;
}

static inline void lp_store(double *a, lp_v2 v) { memcpy(a, &v, sizeof v); }

static void lp_pivot(lp *p, int r, int k)
{
    const int ncol = p->rhs + 1;
    double *pr = p->t[r];
    double inv = 1.0 / pr[k];
    for (int c = 0; c < ncol; c++)
        pr[c] *= inv;
    pr[k] = 1.0;
    for (int i = 0; i < p->m + 2; i++) {
        if (i == r)
            continue;
        double f = p->t[i][k];
        if (f == 0)
            continue;
        double *ri = p->t[i];
        const lp_v2 fv = {f, f};
        int c = 0;
        for (; c + 2 <= ncol; c += 2)
            lp_store(ri + c, lp_load(ri + c) - fv * lp_load(pr + c));
        for (; c < ncol; c++)
            ri[c] -= f * pr[c];
        ri[k] = 0.0;
    }
    p->basis[r] = k;
}

/* Minimise the objective in row obj, letting columns < ncand enter. Returns
 * 0 at an optimum, -1 if unbounded or out of iterations. */
static int lp_run(lp *p, int obj, int ncand)
{
    for (;;) {
        if (++p->iter > LP_MAX_ITER)
            return -1;
        const double *cost = p->t[obj];
        int k = -1;
        if (p->iter <= LP_BLAND_AFTER) {
            double most = -LP_EPS;
            for (int c = 0; c < ncand; c++)
                if (cost[c] < most) {
                    most = cost[c];
                    k = c;
                }
        } else {
            for (int c = 0; c < ncand && k < 0; c++)
                if (cost[c] < -LP_EPS)
                    k = c;
        }
        if (k < 0)
            return 0;
        int r = -1;
        double best = INFINITY;
        for (int i = 0; i < p->m; i++) {
            double a = p->t[i][k];
            if (a <= LP_PIV)
                continue;
            double q = p->t[i][p->rhs] / a;
            /* Ties (degenerate rows) go to the smallest basic index: Bland. */
            if (r < 0 || q < best - 1e-15 || (q <= best + 1e-15 && p->basis[i] < p->basis[r])) {
                best = r < 0 || q < best ? q : best;
                r = i;
            }
        }
        if (r < 0)
            return -1;
        lp_pivot(p, r, k);
    }
}

/* C is nj x nz (row j: C_j), d has nj entries. Writes z (nz) and the
 * optimum t. C is read only. Returns 0, or -1 on a solver failure. */
static int minmax_lp(int nz, int nj, double C[][MAXZ], const double *d, double *z,
                     double *t_out)
{
    lp p;
    p.m = nz + 1;
    p.n = 2 * nj;
    p.rhs = p.n + p.m;
    p.iter = 0;
    memset(p.t, 0, sizeof(p.t));
    for (int j = 0; j < nj; j++) {
        for (int i = 0; i < nz; i++) {
            p.t[i][2 * j] = -C[j][i];
            p.t[i][2 * j + 1] = C[j][i];
        }
        p.t[nz][2 * j] = 1.0;
        p.t[nz][2 * j + 1] = 1.0;
        p.t[p.m][2 * j] = -d[j]; /* phase II: minimise -sum d_j (u_j - v_j) */
        p.t[p.m][2 * j + 1] = d[j];
    }
    p.t[nz][p.rhs] = 1.0;
    for (int i = 0; i < p.m; i++) {
        p.t[i][p.n + i] = 1.0;
        p.basis[i] = p.n + i;
    }
    /* Phase I reduced costs: minus the column sums over the rows. */
    for (int c = 0; c < p.n; c++) {
        double s = 0;
        for (int i = 0; i < p.m; i++)
            s += p.t[i][c];
        p.t[p.m + 1][c] = -s;
    }
    p.t[p.m + 1][p.rhs] = -1.0;

    if (lp_run(&p, p.m + 1, p.n) != 0)
        return -1;
    if (p.t[p.m + 1][p.rhs] < -1e-9) /* -(sum of artificials) stays negative */
        return -1;
    /* Artificials left in the basis sit at zero: swap them for a structural
     * column where the row allows; a row with none is redundant. */
    for (int i = 0; i < p.m; i++) {
        if (p.basis[i] < p.n)
            continue;
        int k = -1;
        double big = LP_PIV;
        for (int c = 0; c < p.n; c++)
            if (fabs(p.t[i][c]) > big) {
                big = fabs(p.t[i][c]);
                k = c;
            }
        if (k >= 0)
            lp_pivot(&p, i, k);
    }
    p.iter = 0;
    if (lp_run(&p, p.m, p.n) != 0)
        return -1;
    for (int i = 0; i < nz; i++)
        z[i] = p.t[p.m][p.n + i];
    *t_out = p.t[p.m][p.n + nz];
    return 0;
}

/* ---- the solve ------------------------------------------------------------------ */

static void unsupported(libra_statics *out)
{
    out->supported = 0;
    out->within_limits = 0;
    out->ratio = INFINITY;
    out->ratio_leg = out->ratio_joint = -1;
    out->peak_torque = 0;
    out->power = INFINITY;
    memset(out->force, 0, sizeof(out->force));
}

static am_status solve(const libra_model *m, const libra_stance *s, const geom *gp,
                       libra_statics *out);

am_status libra_statics_solve(const libra_model *m, const libra_stance *s,
                              libra_statics *out)
{
    geom g;
    geometry(m, s, &g);
    return solve(m, s, &g, out);
}

am_status libra_statics_solve_fk(const libra_model *m, const libra_stance *s,
                                 const libra_leg_points pt[LIBRA_N_LEGS], libra_statics *out)
{
    geom g;
    memcpy(g.pt, pt, sizeof g.pt);
    geometry_of_points(m, s, &g);
    return solve(m, s, &g, out);
}

static am_status solve(const libra_model *m, const libra_stance *s, const geom *g,
                       libra_statics *out)
{
    memset(out, 0, sizeof(*out));
    out->com[0] = g->com[0];
    out->com[1] = g->com[1];

    int legs[LIBRA_N_LEGS], k = 0;
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        if (s->grasp[i])
            legs[k++] = i;
    out->n_grasp = k;
    /* Free legs hang from their hips whatever else happens. */
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        if (!s->grasp[i])
            for (int j = 0; j < LIBRA_N_JOINTS; j++)
                out->torque[i][j] = g->grav[i][j];
    if (k < 2) {
        unsupported(out);
        return AM_OK;
    }

    /* The moment equation e . u = r on the free forces u. */
    const int L = legs[k - 1], nu = 2 * (k - 1), nz = nu - 1;
    const double *pl = g->pt[L].foot;
    double e[MAXU], ee = 0;
    for (int a = 0; a < k - 1; a++) {
        const double *pa = g->pt[legs[a]].foot;
        e[2 * a] = -(pa[1] - pl[1]);
        e[2 * a + 1] = pa[0] - pl[0];
        ee += e[2 * a] * e[2 * a] + e[2 * a + 1] * e[2 * a + 1];
    }
    if (ee < 1e-18) { /* all feet at one point (1e-9 m): no moment balance */
        unsupported(out);
        return AM_OK;
    }
    const double weight = m->total_weight;
    const double r = -(pl[0] - g->com[0]) * weight;
    double u0[MAXU], N[MAXU][MAXZ];
    for (int a = 0; a < nu; a++)
        u0[a] = r * e[a] / ee;
    {
        /* Householder H = I - 2 v v^T / v.v maps e onto the first axis; its
         * other columns span e's orthogonal complement. */
        double v[MAXU] = {0}, norm = sqrt(ee); /* = {0}: -O1 cannot see nu >= 2 */
        for (int a = 0; a < nu; a++)
            v[a] = e[a];
        v[0] += e[0] >= 0 ? norm : -norm;
        double vv = 0;
        for (int a = 0; a < nu; a++)
            vv += v[a] * v[a];
        for (int a = 0; a < nu; a++)
            for (int c = 1; c < nu; c++)
                N[a][c - 1] = (a == c ? 1.0 : 0.0) - 2.0 * v[a] * v[c] / vv;
    }
    /* f_L at z = 0, and how f_L moves with z. */
    double fl0[2] = {0.0, weight}, nl[2][MAXZ];
    for (int c = 0; c < nz; c++)
        nl[0][c] = nl[1][c] = 0;
    for (int a = 0; a < k - 1; a++)
        for (int x = 0; x < 2; x++) {
            fl0[x] -= u0[2 * a + x];
            for (int c = 0; c < nz; c++)
                nl[x][c] -= N[2 * a + x][c];
        }

    /* Each grasping joint's torque / limit as b_j + C_j . z. */
    double C[MAXJ][MAXZ], b[MAXJ];
    int nj = 0;
    for (int a = 0; a < k; a++) {
        const int i = legs[a];
        const double *f0 = a < k - 1 ? &u0[2 * a] : fl0;
        for (int j = 0; j < LIBRA_N_JOINTS; j++, nj++) {
            double lv[2];
            lever(g, i, j, lv);
            const double inv = 1.0 / m->actuator[j].torque_limit;
            b[nj] = (g->grav[i][j] + contact_torque(lv, f0)) * inv;
            for (int c = 0; c < nz; c++) {
                double nx = a < k - 1 ? N[2 * a][c] : nl[0][c];
                double ny = a < k - 1 ? N[2 * a + 1][c] : nl[1][c];
                C[nj][c] = (lv[1] * nx - lv[0] * ny) * inv;
            }
        }
    }

    double z[MAXZ] = {0};
    if (nz == 1) {
        double a1[MAXJ];
        for (int j = 0; j < nj; j++)
            a1[j] = C[j][0];
        minmax_1d(nj, a1, b, &z[0]);
    } else {
        /* Scale z's columns to O(1) so the simplex tolerances mean the same
         * for every stance; a column that moves no torque is dropped. */
        double scale[MAXZ];
        for (int c = 0; c < nz; c++) {
            double big = 0;
            for (int j = 0; j < nj; j++)
                big = fabs(C[j][c]) > big ? fabs(C[j][c]) : big;
            scale[c] = big > 1e-300 ? 1.0 / big : 0.0;
            for (int j = 0; j < nj; j++)
                C[j][c] *= scale[c];
        }
        double t;
        if (minmax_lp(nz, nj, C, b, z, &t) != 0) {
            unsupported(out);
            return AM_ERR_INTERNAL;
        }
        for (int c = 0; c < nz; c++)
            z[c] *= scale[c];
    }

    /* The forces, then every torque from them (one formula for all). */
    for (int a = 0; a < k; a++) {
        const int i = legs[a];
        for (int x = 0; x < 2; x++) {
            double f = a < k - 1 ? u0[2 * a + x] : fl0[x];
            for (int c = 0; c < nz; c++)
                f += (a < k - 1 ? N[2 * a + x][c] : nl[x][c]) * z[c];
            out->force[i][x] = f;
        }
    }
    torques_at(g, &out->force[0][0], out->torque);

    out->supported = 1;
    out->ratio = -1;
    for (int i = 0; i < LIBRA_N_LEGS; i++)
        for (int j = 0; j < LIBRA_N_JOINTS; j++) {
            double tq = fabs(out->torque[i][j]);
            double q = tq / m->actuator[j].torque_limit;
            if (q > out->ratio) {
                out->ratio = q;
                out->ratio_leg = i;
                out->ratio_joint = j;
            }
            if (tq > out->peak_torque)
                out->peak_torque = tq;
        }
    out->within_limits = out->ratio <= 1.0;
    out->power = libra_statics_power(m, &out->torque[0][0]);
    return AM_OK;
}
