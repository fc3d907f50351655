"""The sampled-data closed loop as one C translation unit around the controller's library.

The unit includes ``<prefix>_controller.c`` — the file ``robustarm export`` writes for the same
design, byte for byte but for the provenance comment — and adds the plant's forward dynamics
(:mod:`robustarm.codegen.plant_c`) and the loop of :func:`robustarm.simulate.simulate`:

- at t_k = k·T_s the controller's ``*_step`` reads q, q̇ and the reference, gives τ_k;
- the running metrics see the sample (``metrics.accumulate_sample``), the log keeps it every
  ``log_every`` samples (q, q̇, τ and the law's ``*_log``);
- a non-finite τ ends the run (``options.torque_status``); otherwise τ is held over
  [t_k, t_{k+1}) and the plant integrated by RK4 with ``substeps`` steps
  (``integrators.rk4_stage`` / ``rk4_combine``), then ``options.state_status`` applies.

One exported function runs ``b0 … b1 − 1`` of a batch (``robustarm_runs``), so threads can
share a batch; each run reads its row of plant_p and of the initial states and writes only its
own rows: a run's numbers do not depend on the batch or the thread that ran it.

The loop's own arithmetic (RK4, the metrics, the status rules) is written here in C beside the
Python kernels it mirrors (named above); the tests hold the two to the golden record.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from robustarm.metrics import (
    ACC_EFFORT,
    ACC_FINAL,
    ACC_LAST_OUT,
    ACC_LATE_COUNT,
    ACC_LATE_MAX,
    ACC_LATE_SUM_SQ,
    ACC_MAX,
    ACC_MAX_TAU,
    ACC_SUM_SQ,
    ACC_TV,
    RUNNING_ROWS,
)
from robustarm.options import BOUND_EXCEEDED, OK, STATE_NOT_FINITE, TORQUE_NOT_FINITE

if TYPE_CHECKING:  # the generator imports sympy: not for loading a built loop
    from robustarm.codegen.source import Library

ENTRY = "robustarm_runs"

LOOP = """
/* == the closed loop (robustarm.fast.loop_c) ============================================== */

#define ACC(r, i) acc[(r) * N + (i)]

static void accumulate_sample(double *acc, long k, double t, double t_prev, int late,
    const double *q_d, const double *q, const double *tau, double *tau_prev, double tolerance)
{
    /* metrics.accumulate_sample */
    int i, outside = 0;
    for (i = 0; i < N; ++i) {
        const double err = q_d[i] - q[i];
        const double a = fabs(err);
        ACC(@SUM_SQ@, i) += err * err;
        ACC(@MAX@, i) = fmax(ACC(@MAX@, i), a);
        if (late) {
            ACC(@LATE_SUM_SQ@, i) += err * err;
            ACC(@LATE_MAX@, i) = fmax(ACC(@LATE_MAX@, i), a);
        }
        ACC(@FINAL@, i) = a;
        ACC(@MAX_TAU@, i) = fmax(ACC(@MAX_TAU@, i), fabs(tau[i]));
        if (k > 0) {
            ACC(@TV@, i) += fabs(tau[i] - tau_prev[i]);
            ACC(@EFFORT@, 0) += tau_prev[i] * tau_prev[i] * (t - t_prev);
        }
        tau_prev[i] = tau[i];
        outside = outside || a > tolerance;
    }
    if (late) ACC(@LATE_COUNT@, 0) += 1.0;
    if (outside) ACC(@LAST_OUT@, 0) = (double)k;
    else if (k == 0) ACC(@LAST_OUT@, 0) = -1.0;
}

static int torque_status(const double *tau)
{
    /* options.torque_status */
    int i;
    for (i = 0; i < N; ++i)
        if (!isfinite(tau[i])) return @TORQUE_NOT_FINITE@;
    return @OK@;
}

static int state_status(const double *x, double bound)
{
    /* options.state_status */
    double largest = 0.0;
    int i;
    for (i = 0; i < 2 * N; ++i) {
        if (!isfinite(x[i])) return @STATE_NOT_FINITE@;
        largest = fmax(largest, fabs(x[i]));
    }
    return largest > bound ? @BOUND_EXCEEDED@ : @OK@;
}

@PLANT_ACCELERATION@
static void derivative(const double *plant_p, const double *x, const double *tau, double *out)
{
    /* ẋ = [q̇; q̈] under the held τ */
    int i;
    for (i = 0; i < N; ++i) out[i] = x[N + i];
    plant_forward(plant_p, x, x + N, tau, out + N);
}

static long run_one(const double *plant_p, double *x, const double *refs, long steps, double dt,
    long substeps, double bound, long log_every, long rows, double late_start,
    double tolerance, double *series, double *signals, double *acc, int with_metrics,
    double *rho_final)
{
    @PREFIX@_state s;
    double tau[N], tau_prev[N], xs[2 * N], ks[4][2 * N], logged[@LOG_SIZE@ + 1];
    const double h = dt / (double)substeps;
    long k;
    int i, status = @OK@;
    for (i = 0; i < N; ++i) tau_prev[i] = 0.0;
    @PREFIX@_init(&s, x, x + N);
    @SET_PLANT@
    *rho_final = 0.0;
    for (k = 0; k <= steps; ++k) {
        const double t = (double)k * dt;
        const double *q_d = refs + k * N;
        const double *dq_d = refs + (steps + 1) * N + k * N;
        const double *ddq_d = refs + 2 * (steps + 1) * N + k * N;
        long sub;
        int stage;
        @PREFIX@_step(&s, t, x, x + N, q_d, dq_d, ddq_d, tau);
        @PREFIX@_log(&s, logged);
        @RHO@
        if (with_metrics)
            accumulate_sample(acc, k, t, (double)(k - 1) * dt, t >= late_start, q_d, x, tau,
                              tau_prev, tolerance);
        if (k % log_every == 0 && k / log_every < rows) {
            const long r = k / log_every;
            int j;
            for (i = 0; i < N; ++i) {
                series[(0 * rows + r) * N + i] = x[i];
                series[(1 * rows + r) * N + i] = x[N + i];
                series[(2 * rows + r) * N + i] = tau[i];
            }
            for (j = 0; j < @LOG_SIZE@; ++j) signals[j * rows + r] = logged[j];
        }
        status = torque_status(tau);
        if (status != @OK@) return status * (steps + 1) + k;
        if (k == steps) break;
        /* τ held over [t_k, t_k+1) (ZOH); RK4 with `substeps` steps (integrators.rk4_step) */
        for (sub = 0; sub < substeps; ++sub) {
            for (stage = 0; stage < 4; ++stage) {
                if (stage == 0) {
                    for (i = 0; i < 2 * N; ++i) xs[i] = x[i];
                } else {
                    const double c = stage == 3 ? h : 0.5 * h;
                    for (i = 0; i < 2 * N; ++i) xs[i] = x[i] + c * ks[stage - 1][i];
                }
                derivative(plant_p, xs, tau, ks[stage]);
            }
            for (i = 0; i < 2 * N; ++i)
                x[i] = x[i] + (h / 6.0) * (ks[0][i] + 2 * ks[1][i] + 2 * ks[2][i] + ks[3][i]);
        }
        status = state_status(x, bound);
        if (status != @OK@) return status * (steps + 1) + k;
    }
    return steps;
}

/* Runs b0 … b1 − 1 of a batch. Per run b: plant_p + b·n_params its varying plant parameters,
   x + b·2N its initial state (overwritten with the last), series + b·3·rows·N, signals +
   b·LOG_SIZE·rows, acc + b·RUNNING_ROWS·N; outcome[b] = status·(steps + 1) + k_last. */
void @ENTRY@(long b0, long b1, long n_params, const double *plant_p, double *x,
    const double *refs, long steps, double dt, long substeps, double bound, long log_every,
    long rows, double late_start, double tolerance, double *series, double *signals, double *acc,
    long *outcome, double *rho_final, int with_metrics)
{
    long b;
    for (b = b0; b < b1; ++b)
        outcome[b] = run_one(plant_p + b * n_params, x + b * 2 * N, refs, steps, dt, substeps,
                             bound, log_every, rows, late_start, tolerance,
                             series + b * 3 * rows * N, signals + b * @LOG_SIZE@ * rows,
                             acc + b * @ROWS@ * N, with_metrics, rho_final + b);
}
"""


# The privileged q̈ the robust law may read (codegen.laws.robust.PLANT_ACCELERATION).
PLANT_ACCELERATION = """static void plant_acceleration(const double *plant_p, const double q[N],
    const double dq[N], const double tau[N], double ddq[N])
{
    plant_forward(plant_p, q, dq, tau, ddq);
}
"""


def loop_source(lib: Library, plant: str, *, privileged: bool, rho_index: int | None) -> str:
    """The translation unit: the controller's source (included by name, so the file compiled is
    the file written), the plant's ``plant_forward`` text and the loop."""
    values = {
        "SUM_SQ": ACC_SUM_SQ,
        "MAX": ACC_MAX,
        "LATE_SUM_SQ": ACC_LATE_SUM_SQ,
        "LATE_MAX": ACC_LATE_MAX,
        "FINAL": ACC_FINAL,
        "MAX_TAU": ACC_MAX_TAU,
        "TV": ACC_TV,
        "EFFORT": ACC_EFFORT,
        "LATE_COUNT": ACC_LATE_COUNT,
        "LAST_OUT": ACC_LAST_OUT,
        "ROWS": RUNNING_ROWS,
        "OK": OK,
        "TORQUE_NOT_FINITE": TORQUE_NOT_FINITE,
        "STATE_NOT_FINITE": STATE_NOT_FINITE,
        "BOUND_EXCEEDED": BOUND_EXCEEDED,
        "PREFIX": lib.prefix,
        "LOG_SIZE": f"{lib.prefix.upper()}_LOG_SIZE",
        "ENTRY": ENTRY,
        "SET_PLANT": "s.plant = plant_p;" if privileged else "(void)0;",
        "PLANT_ACCELERATION": PLANT_ACCELERATION if privileged else "",
        "RHO": "(void)0;" if rho_index is None else f"*rho_final = logged[{rho_index}];",
    }
    text = LOOP
    for key, value in values.items():
        text = text.replace(f"@{key}@", str(value))
    head = (
        "/* robustarm's compiled closed loop: generated, do not edit. */\n"
        f'#include "{lib.source_name}"\n\n'
        "/* == the plant (robustarm.codegen.plant_c) ========================================= */\n"
    )
    return head + plant + "\n" + text


__all__ = ["ENTRY", "loop_source"]
